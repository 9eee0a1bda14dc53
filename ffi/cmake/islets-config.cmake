# find_package(islets) for a prefix that `cargo cinstall -p islets-ffi` installed
# (PREFIX/share/islets/cmake/islets-config.cmake). Imported targets:
#   islets::islets         the shared library, libislets.so.ABI_MAJOR
#   islets::islets_static  the static library, with the system libraries it needs
# Both carry the include directory of <islets.h>.
if(TARGET islets::islets)
  return()
endif()

get_filename_component(_islets_prefix "${CMAKE_CURRENT_LIST_DIR}/../../.." ABSOLUTE)
set(_islets_libdirs "${_islets_prefix}/lib" "${_islets_prefix}/lib64")
if(CMAKE_LIBRARY_ARCHITECTURE)
  list(APPEND _islets_libdirs "${_islets_prefix}/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
endif()

find_path(ISLETS_INCLUDE_DIR islets.h
  PATHS "${_islets_prefix}/include/islets" NO_DEFAULT_PATH)
find_library(ISLETS_SHARED_LIBRARY NAMES libislets.so PATHS ${_islets_libdirs} NO_DEFAULT_PATH)
find_library(ISLETS_STATIC_LIBRARY NAMES libislets.a PATHS ${_islets_libdirs} NO_DEFAULT_PATH)

include(FindPackageHandleStandardArgs)
set(islets_CONFIG "${CMAKE_CURRENT_LIST_FILE}")
find_package_handle_standard_args(islets CONFIG_MODE
  REQUIRED_VARS ISLETS_INCLUDE_DIR ISLETS_SHARED_LIBRARY ISLETS_STATIC_LIBRARY)
if(NOT islets_FOUND)
  return()
endif()

add_library(islets::islets SHARED IMPORTED)
set_target_properties(islets::islets PROPERTIES
  IMPORTED_LOCATION "${ISLETS_SHARED_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${ISLETS_INCLUDE_DIR}")
# The SONAME the shared library carries, so that executables record it.
get_filename_component(_islets_real "${ISLETS_SHARED_LIBRARY}" REALPATH)
get_filename_component(_islets_real_name "${_islets_real}" NAME)
string(REGEX REPLACE "^(libislets\\.so\\.[0-9]+).*" "\\1" _islets_soname "${_islets_real_name}")
set_target_properties(islets::islets PROPERTIES IMPORTED_SONAME "${_islets_soname}")

# A Rust static library needs the system libraries of Rust's std
# (`rustc --print native-static-libs`; islets.pc's Libs.private).
find_package(Threads REQUIRED)
add_library(islets::islets_static STATIC IMPORTED)
set_target_properties(islets::islets_static PROPERTIES
  IMPORTED_LOCATION "${ISLETS_STATIC_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${ISLETS_INCLUDE_DIR}"
  INTERFACE_LINK_LIBRARIES "Threads::Threads;m;dl;rt;util")
