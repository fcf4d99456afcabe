// Golden-trajectory regression test for a C++ host: record the run once, commit
// the file, and verify it with every new build. The run and the command line are
// those of examples/c/trace_golden.c:
//
//   trace_golden record FILE [--precision 32|64|128] [--poly] [--tc T]
//   trace_golden verify FILE
//
// verify exits 0 when this build reproduces the file, 1 (printing the first
// divergence) when it does not, 2 when the file cannot be read or is damaged.
#include <granular.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace gr = granular;

static int record(const std::string &path, gr::Precision precision, bool poly, double tc) {
    const std::size_t n = 400;
    gr::Scene scene = gr::Scene::lattice(n, 0.25);
    scene.seed(7).thermalise(2.0).restitution(gr::Law::MomentumExchange, 0.9).tc(tc).precision(precision);
    if (poly) {
        std::vector<double> d(n), m(n);
        for (std::size_t i = 0; i < n; i++) {
            d[i] = i % 2 == 0 ? 0.02 : 0.0275;
            m[i] = d[i] * d[i];
        }
        scene.per_disk(d, m);
    }
    gr::Simulation sim(scene);
    gr::TraceRecorder rec(sim, path, gr::TraceDetail::Collisions, 500, 2000, "trace example: N = 400");
    rec.advance_collisions(1500);
    rec.set_restitution(gr::Law::MomentumExchange, 0.8, tc);
    rec.advance_collisions(1500);
    std::uint64_t events = rec.events();
    gr::Simulation final_state = rec.finish();
    std::printf("recorded %s: %llu events, final state hash %016llx\n", path.c_str(),
                static_cast<unsigned long long>(events),
                static_cast<unsigned long long>(final_state.state_hash()));
    return 0;
}

static int verify(const std::string &path) {
    gr::TraceComparison c = gr::verify_trace(path);
    if (!c.agree) {
        std::cerr << "GOLDEN TRAJECTORY MISMATCH in " << path << ": first divergence at event "
                  << c.divergence.event << "\n" << c.message << "\n";
        return 1;
    }
    std::cout << "agree: " << path << " is reproduced by libgranular " << gr::version() << "\n";
    return 0;
}

int main(int argc, char **argv) {
    try {
        gr::check_abi();
        std::vector<std::string> a(argv + 1, argv + argc);
        if (a.size() == 2 && a[0] == "verify") {
            return verify(a[1]);
        }
        if (a.size() >= 2 && a[0] == "record") {
            gr::Precision p = gr::Precision::F64;
            bool poly = false;
            double tc = 0.0;
            std::size_t i = 2;
            for (; i < a.size(); i++) {
                if (a[i] == "--poly") {
                    poly = true;
                } else if (a[i] == "--precision" && i + 1 < a.size()) {
                    p = static_cast<gr::Precision>(std::stoi(a[++i]));
                } else if (a[i] == "--tc" && i + 1 < a.size()) {
                    tc = std::stod(a[++i]);
                } else {
                    break;
                }
            }
            if (i == a.size()) {
                return record(a[1], p, poly, tc);
            }
        }
        std::cerr << "usage: trace_golden record FILE [--precision 32|64|128] [--poly] [--tc T]\n"
                     "       trace_golden verify FILE\n";
        return 2;
    } catch (const gr::Error &e) {
        std::cerr << e.what() << "\n";
        return 2;
    }
}
