// tinygltf's implementation, compiled with the fuzz targets' instrumentation (the main build
// links Debian's libtinygltf instead). Images are never decoded by our loader, so stb_image is
// left out.
#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>
