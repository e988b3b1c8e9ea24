# A consumer of an installed dembond (scripts/install.sh --prefix DIR), through its CMake package:
#   cmake -S c_examples/cmake_consumer -B build -DCMAKE_PREFIX_PATH=DIR && cmake --build build
# -DDEMBOND_STATIC=ON links libdembond.a (dembond::dembond_static) instead of the shared library.
cmake_minimum_required(VERSION 3.16)
project(dembond_cmake_consumer LANGUAGES CXX)

option(DEMBOND_STATIC "link dembond::dembond_static instead of dembond::dembond" OFF)
find_package(dembond 0.2 REQUIRED)

add_executable(consumer main.cpp)
set_target_properties(consumer PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)
if(DEMBOND_STATIC)
  target_link_libraries(consumer PRIVATE dembond::dembond_static)
else()
  target_link_libraries(consumer PRIVATE dembond::dembond)
endif()
