/** The file names of a ROS map_server map: its description and its image (kept apart from the reader, so the page's main chunk does not carry the YAML library). */
export const MAP_YAML_NAME = /\.ya?ml$/i;
export const MAP_IMAGE_NAME = /\.pgm$/i;
