// A fixed amount of controller work for instruction counting (valgrind --tool=callgrind):
//   mrf_step_count DIMENSION STEPS   (DIMENSION 2 or 3)
// runs STEPS MrfController::step calls on the benchmark clique and prints the last output.
// Two runs with different STEPS give the instructions of one warm step by difference.
#include "mrf_cliques.hpp"

#include "flock/core/mrf_controller.hpp"

#include <charconv>
#include <cstdio>
#include <string_view>

int main(int argc, char** argv) {
  int dimension = 0, steps = 0;
  auto parse = [](std::string_view s, int& out) {
    const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc{} && r.ptr == s.data() + s.size();
  };
  if (argc != 3 || !parse(argv[1], dimension) || !parse(argv[2], steps) || (dimension != 2 && dimension != 3) ||
      steps < 1) {
    std::fprintf(stderr, "usage: mrf_step_count DIMENSION(2|3) STEPS(>=1)\n");
    return 2;
  }
  const auto params = dimension == 2 ? flock::bench::params_2d() : flock::bench::params_3d();
  auto sut = flock::core::MrfController::create(params);
  if (!sut) {
    std::fprintf(stderr, "mrf_step_count: %s\n", sut.error().message.c_str());
    return 2;
  }
  const auto c = flock::bench::make_clique(dimension);
  flock::core::ControlOutput out;
  for (int i = 0; i < steps; ++i) out = sut->step(c.self, c.neighbours, c.leader, params.period_s);
  std::printf("isa %.*s chosen %d energy %.17g iterations %d\n", static_cast<int>(sut->isa().size()), sut->isa().data(),
              out.chosen_index, out.chosen_energy, out.iterations);
  return 0;
}
