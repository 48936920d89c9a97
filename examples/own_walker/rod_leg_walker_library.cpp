// The rod-legged walker as a library the Python module loads (docs/python.md, docs/own_walker.md):
//
//     import stridemap
//     stridemap.load_walker("build-own/librod_leg_walker.so")
//     stridemap.analyze(stridemap.Config("own_walker.yaml"))
#include "rod_leg_walker.hpp"

STRIDEMAP_WALKER_LIBRARY { stridemap::register_walker<stridemap::DerivedSystem<own_walker::RodLegWalker>>(); }
