// tinygltf's implementation, compiled here with Draco support (Debian's libtinygltf is built without it, and
// Debian's libdraco carries an older, clashing tinygltf copy: this static one must be the only one we link).
// Images are never decoded: collision cooking needs none (TINYGLTF_NO_STB_IMAGE, set for every includer).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
