// Sub-commands of the `coray` program.
#pragma once

namespace coray::cli {

int run_info(int argc, char** argv);
int run_render(int argc, char** argv);
int run_brdf(int argc, char** argv);

}  // namespace coray::cli
