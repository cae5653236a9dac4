/// The toml++ parser, compiled once here for the fuzz targets (the other files of the fuzz
/// build include toml++ as declarations only, TOML_HEADER_ONLY=0), so that it is built with
/// the same coverage instrumentation and sanitizers as abrade's own code.

#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
