// flock-ctl: the operator tool (see ctl.hpp).
#include "ctl.hpp"

int main(int argc, char** argv) { return flock::ctl::run_ctl(argc, argv); }
