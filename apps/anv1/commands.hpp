#pragma once
/// \file Every subcommand registers itself on the root app with a setup_X function, defined in its
/// own file (X.cpp). Each adds options bound to an options struct and a callback that calls run_X.

#include <CLI/CLI.hpp>

namespace anv1::cli {

void setup_flappy(CLI::App& root);   // flappy.cpp: flappy train | play | compare (flappy_train.cpp, ...)
void setup_dataset(CLI::App& root);  // dataset.cpp: render LocNet training images
void setup_locnet(CLI::App& root);   // locnet.cpp: locnet classify | eval
void setup_center(CLI::App& root);   // center.cpp: the object-centering experiment
void setup_lifelong(CLI::App& root);  // lifelong.cpp: one population through a schedule of changed worlds
void setup_track(CLI::App& root);    // track.cpp: tracking a moving object
void setup_nao(CLI::App& root);      // nao.cpp: nao probe | sim
void setup_reproduce(CLI::App& root);  // reproduce.cpp: the paper's experiments

}  // namespace anv1::cli
