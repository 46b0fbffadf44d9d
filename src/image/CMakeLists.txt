# 8-bit RGB images, PNG read/write, downscale, comparison and contact sheets. GL-free: review pages, goldens
# and the renderer all use it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(gesture_image STATIC image.cc draw.cc)
target_include_directories(gesture_image PUBLIC "${PROJECT_SOURCE_DIR}/src")
target_link_libraries(gesture_image PUBLIC gesture_core PRIVATE PkgConfig::STB)
