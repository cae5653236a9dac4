/// abrade command line: one subcommand per job (run, bench, ...). Every subcommand
/// turns an InputError into exit code 2 and a NumericalError into exit code 3.

#include "Commands.hpp"
#include "abrade/core/Error.hpp"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

int main(int argc, char** argv) {
    CLI::App app{"abrade: discrete element simulation of granular materials whose particles wear"};
    app.require_subcommand(1);
    abrade::app::registerCommands(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : abrade::exit_code::kInputError;
    } catch (const abrade::InputError& e) {
        fmt::print(stderr, "abrade: error: {}\n", e.what());
        return abrade::exit_code::kInputError;
    } catch (const abrade::NumericalError& e) {
        fmt::print(stderr, "abrade: numerical fault: {}\n", e.what());
        return abrade::exit_code::kNumericalError;
    }
    return abrade::exit_code::kOk;
}
