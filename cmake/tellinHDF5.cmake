# tellin_find_hdf5([REQUIRED]): provide the target hdf5::hdf5 (HDF5's C API)
# and set HDF5_FOUND.
#
# CMake's FindHDF5 looks for the C library only when the C language is
# enabled, so a consumer whose CMakeLists says project(app CXX) could not find
# HDF5 through it. There, the library and header are searched for directly
# (Debian keeps them under hdf5/serial; HDF5_ROOT is honoured), and an
# imported hdf5::hdf5 is made under the name FindHDF5 uses, which FindHDF5
# itself leaves alone if a later find_package(HDF5) runs.
function(tellin_find_hdf5)
  set(_args ${ARGN})
  if(NOT TARGET hdf5::hdf5)
    get_property(_tellin_languages GLOBAL PROPERTY ENABLED_LANGUAGES)
    if("C" IN_LIST _tellin_languages)
      find_package(HDF5 COMPONENTS C ${_args})
    else()
      find_path(TELLIN_HDF5_INCLUDE_DIR hdf5.h
                HINTS ${HDF5_ROOT} $ENV{HDF5_ROOT} PATH_SUFFIXES include hdf5/serial include/hdf5/serial)
      find_library(TELLIN_HDF5_LIBRARY NAMES hdf5_serial hdf5
                   HINTS ${HDF5_ROOT} $ENV{HDF5_ROOT} PATH_SUFFIXES lib hdf5/serial lib/hdf5/serial)
      if(TELLIN_HDF5_INCLUDE_DIR AND TELLIN_HDF5_LIBRARY)
        add_library(hdf5::hdf5 UNKNOWN IMPORTED)
        set_target_properties(hdf5::hdf5 PROPERTIES IMPORTED_LOCATION "${TELLIN_HDF5_LIBRARY}"
                              INTERFACE_INCLUDE_DIRECTORIES "${TELLIN_HDF5_INCLUDE_DIR}")
        set(HDF5_FOUND TRUE)
      else()
        set(HDF5_FOUND FALSE)
        if("REQUIRED" IN_LIST _args)
          message(FATAL_ERROR "tellin: HDF5's C library not found (hdf5.h: ${TELLIN_HDF5_INCLUDE_DIR}, "
                              "library: ${TELLIN_HDF5_LIBRARY}); install libhdf5-dev or set HDF5_ROOT")
        endif()
      endif()
    endif()
  else()
    set(HDF5_FOUND TRUE)
  endif()
  set(HDF5_FOUND ${HDF5_FOUND} PARENT_SCOPE)
endfunction()
