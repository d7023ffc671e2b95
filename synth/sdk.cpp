// The shared library's own translation unit: its code is swh_synth's, linked whole
// (synth/CMakeLists.txt); synth/sdk.map says what of it a game sees.
#include "swh/character.hpp"
