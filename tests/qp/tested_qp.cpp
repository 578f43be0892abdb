// FLEET_QP_TESTED: which solver the battery's N = 3 instances run on (tested_qp.hpp).
#include "tested_qp.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace fleet::test {

namespace {
bool read_tested() {
    const char* v = std::getenv("FLEET_QP_TESTED");
    if (v == nullptr || std::strcmp(v, "dense") == 0) return false;
    if (std::strcmp(v, "diagonal") == 0) return true;
    std::fprintf(stderr, "FLEET_QP_TESTED=%s: want dense or diagonal\n", v);
    std::abort();
}
}  // namespace

bool tested_qp_is_diagonal() {
    static const bool diagonal = read_tested();
    return diagonal;
}

}  // namespace fleet::test
