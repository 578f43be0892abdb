// scenario_verdicts FILE... - the C++ loader's verdict on each scenario file, one line each:
// "accept FILE" or "reject FILE: <the loader's message>". For check_schema_agreement.py,
// which holds the JSON Schema to the same verdicts. Exit 0 unless a file cannot be read.
#include <cstdio>
#include <fstream>
#include <string>

#include "scenario/scenario.hpp"

int main(int argc, char** argv) {
    int code = 0;
    for (int i = 1; i < argc; ++i) {
        std::ifstream in(argv[i]);
        if (!in) {
            std::fprintf(stderr, "scenario_verdicts: %s: cannot open\n", argv[i]);
            code = 2;
            continue;
        }
        fleet::sim::Scenario s;
        std::string error;
        if (fleet::sim::load_scenario(argv[i], s, error)) {
            std::printf("accept %s\n", argv[i]);
        } else {
            std::printf("reject %s: %s\n", argv[i], error.c_str());
        }
    }
    return code;
}
