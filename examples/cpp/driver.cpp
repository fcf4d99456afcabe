// A C++17 host of libgranular through the RAII wrapper bindings/cpp/granular.hpp.
//
// Same run as examples/c/driver.c: N = 2500, rho* = 0.25, r_M = 0.9, seed 42,
// thermalised for 5 collisions per particle, then 100000 collisions in several
// advance calls; prints time, collision count, E/E0 and the state hash.
//
//   driver [--chunks K] [--checkpoint-after J] [--collisions C] [--precision B]
//
// Build (see bindings/README.md):
//   c++ -std=c++17 -Ibindings/cpp examples/cpp/driver.cpp
//       $(pkg-config --cflags --libs granular) -o driver
#include <granular.hpp>

#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

static void report(const granular::Simulation &sim, const std::string &label) {
    std::printf("%-14s t = %-24.17g N_col = %-8" PRIu64 " E/E0 = %-24.17g hash = %016" PRIx64
                "\n",
                label.c_str(), sim.time(), sim.collisions(),
                sim.kinetic_energy() / sim.initial_energy(), sim.state_hash());
}

int main(int argc, char **argv) {
    std::uint64_t chunks = 4, total = 100000, checkpoint_after = 0;
    auto precision = granular::Precision::F64;
    for (int i = 1; i < argc; i += 2) {
        if (i + 1 >= argc) {
            std::fprintf(stderr, "%s: option %s needs a value\n", argv[0], argv[i]);
            return 2;
        }
        std::uint64_t v = std::strtoull(argv[i + 1], nullptr, 10);
        if (std::strcmp(argv[i], "--chunks") == 0 && v > 0) {
            chunks = v;
        } else if (std::strcmp(argv[i], "--checkpoint-after") == 0) {
            checkpoint_after = v;
        } else if (std::strcmp(argv[i], "--collisions") == 0) {
            total = v;
        } else if (std::strcmp(argv[i], "--precision") == 0) {
            // 32, 64 or 128 bits; the library checks the value.
            precision = static_cast<granular::Precision>(static_cast<std::int32_t>(v));
        } else {
            std::fprintf(stderr,
                         "usage: %s [--chunks K] [--checkpoint-after J] [--collisions C]\n",
                         argv[0]);
            return 2;
        }
    }

    try {
        granular::check_abi();
        std::printf("libgranular %s (ABI %u), C++ host\n", granular::version().c_str(),
                    static_cast<unsigned>(gr_abi_version()));

        auto scene = granular::Scene::lattice(2500, 0.25);
        scene.seed(42).thermalise(5.0).restitution(granular::Law::MomentumExchange, 0.9);
        scene.precision(precision);
        granular::Simulation sim(scene);
        report(sim, "start");

        std::uint64_t done = 0;
        for (std::uint64_t k = 1; k <= chunks; k++) {
            std::uint64_t target = total * k / chunks;
            if (sim.advance_collisions(target - done) != granular::Outcome::Reached) {
                std::fprintf(stderr, "advance stopped early\n");
                return 1;
            }
            done = target;
            report(sim, "chunk " + std::to_string(k));
            if (k == checkpoint_after) {
                std::vector<std::uint8_t> bytes = sim.checkpoint();
                sim = granular::Simulation::restore(bytes);  // the old one is destroyed
                std::printf("checkpointed (%zu bytes), destroyed and restored\n", bytes.size());
            }
        }

        std::printf("time       %.17g\n", sim.time());
        std::printf("collisions %" PRIu64 "\n", sim.collisions());
        std::printf("E/E0       %.17g\n", sim.kinetic_energy() / sim.initial_energy());
        std::printf("hash       %016" PRIx64 "\n", sim.state_hash());
    } catch (const granular::Error &e) {
        std::fprintf(stderr, "libgranular error %d: %s\n", static_cast<int>(e.status()), e.what());
        return 1;
    }
    return 0;
}
