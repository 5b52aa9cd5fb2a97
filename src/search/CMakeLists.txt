# The adversary's hot loops in C++: one shared library with a plain C ABI, loaded with ctypes.
# Built by the package's install step (setup.py); by hand:
#   cmake -S src/search -B builds/release -DCMAKE_BUILD_TYPE=Release && cmake --build builds/release
cmake_minimum_required(VERSION 3.16)
project(adversary_search LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_CXX_VISIBILITY_PRESET hidden)

add_library(adversary_search SHARED relaxed_exploration.cc h2_reachability.cc relaxed_capi.cc)
target_compile_options(adversary_search PRIVATE -Wall -Wextra)
# only the extern "C" functions (ADV_API in relaxed_capi.cc) are exported
