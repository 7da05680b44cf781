// tinygltf's implementation, compiled with the fuzz targets' instrumentation (the main build
// links Debian's libtinygltf instead). Our loader and writer install their own image
// callbacks (gltf_document.cpp, gltf_writer.cpp), so stb_image is left out: CMakeLists.txt
// defines TINYGLTF_NO_STB_IMAGE and TINYGLTF_NO_STB_IMAGE_WRITE for every file of the fuzz
// build, which keeps the TinyGLTF class the same in each.
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
