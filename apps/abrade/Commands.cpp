#include "Commands.hpp"

namespace abrade::app {

void registerCommands(CLI::App& app) {
    (void)app;
}

} // namespace abrade::app
