// sphFoam: the weakly compressible SPH time-stepping solver for a case directory.
#include "case/CaseConfig.hpp"
#include "core/Error.hpp"
#include "run/CommandLine.hpp"
#include "run/Solver.hpp"
#ifdef SPHFOAM_HAVE_MPI
#include "parallel/ParallelSolver.hpp"
#endif
#include <iostream>

int main(int argc, char** argv) {
    sph::ToolDescription tool{
        "sphFoam",
        "Advances the particles of a case from its start time to endTime (system/controlDict).\n"
        "SIGINT/SIGTERM (Ctrl-C): writes the current time and stops (exit 0); a second one kills.\n"
        "A numerical fault writes postProcessing/fault/<time>/ and exits 1 (docs/RELIABILITY.md).",
        {{"-engine", "auto|cpu|cuda, overrides controlDict's engine"}},
        {{"-parallel", "run decomposed (mpirun -np N sphFoam -parallel, system/decomposeParDict)"}}};
    return sph::runTool(argc, argv, tool, [](const sph::CommandLine& cmd) {
        sph::SolverOptions opt;
        opt.caseDir = cmd.caseDir;
        std::string e = cmd.get("-engine", "");
        if (e == "cpu")
            opt.engine = sph::EngineChoice::cpu;
        else if (e == "cuda")
            opt.engine = sph::EngineChoice::cuda;
        else if (e == "auto")
            opt.engine = sph::EngineChoice::automatic;
        else if (!e.empty())
            throw sph::Error("sphFoam: -engine must be auto, cpu or cuda, not '" + e + "'");
        if (cmd.has("-parallel")) {
#ifdef SPHFOAM_HAVE_MPI
            sph::runParallelSolver(opt, std::cout);
#else
            throw sph::Error("sphFoam: -parallel needs MPI, and this sphFoam was built without it (install "
                             "libopenmpi-dev, then configure and build again)");
#endif
            return;
        }
        sph::runSolver(opt, std::cout);
    });
}
