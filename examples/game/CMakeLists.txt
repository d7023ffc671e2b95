# A stand-alone game that speaks with a character swh built: it knows swh only as an installed
# package. Configure it against the prefix swh was installed to:
#
#   cmake --install build --prefix /opt/swh
#   cmake -S examples/game -B game-build -DCMAKE_PREFIX_PATH=/opt/swh && cmake --build game-build
#   game-build/tutor_game units.sqlite '{"type": "action-error", "error-type": "late"}' out/reply
cmake_minimum_required(VERSION 3.16)
project(tutor_game LANGUAGES CXX)

find_package(swh 0.1 REQUIRED)

add_executable(tutor_game main.cpp)
target_link_libraries(tutor_game PRIVATE swh::synth)
target_compile_features(tutor_game PRIVATE cxx_std_17)
