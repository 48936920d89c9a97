# The Python module `stridemap` (pybind11, Debian's pybind11-dev and python3-numpy), installed into
# the Python path of Debian's /usr/bin/python3 under the install prefix (docs/python.md).
# NO_EXTRAS: no link-time optimisation (its serial LTRANS link took 9 s against 1 s here, for bindings
# that only call into the library, which is not LTO-compiled either) and no strip.
pybind11_add_module(stridemap_python NO_EXTRAS module.cpp config.cpp controller.cpp analysis.cpp sweeps.cpp convert.cpp walkers.cpp)
set_target_properties(stridemap_python PROPERTIES OUTPUT_NAME stridemap)
target_link_libraries(stridemap_python PRIVATE stridemap glog::glog ${CMAKE_DL_LIBS})
target_compile_definitions(stridemap_python PRIVATE STRIDEMAP_VERSION="${PROJECT_VERSION}")
target_compile_options(stridemap_python PRIVATE -Wall -Wextra)
# site-packages of the interpreter found (Debian: lib/python3.X/dist-packages, on /usr/bin/python3's
# path for the prefixes /usr and /usr/local)
set(STRIDEMAP_PYTHON_INSTALL_DIR "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where the Python module is installed, relative to the prefix")
install(TARGETS stridemap_python LIBRARY DESTINATION ${STRIDEMAP_PYTHON_INSTALL_DIR})
