#pragma once
// Plain, validated structs in SI units, one per case dictionary. The readers in CaseReaders.hpp fill them and
// reject anything unknown, missing, mistyped or out of range with "file:line: key: what is wrong".
#include "physics/Integrators.hpp"
#include "physics/Kernels.hpp"
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace sph {

using Point3 = std::array<double, 3>;

// constant/transportProperties
struct TransportProperties {
    double rho0 = 1000;       // kg/m^3
    double gamma = 7;         // -, Tait exponent
    std::optional<double> c0; // m/s, reference speed of sound; exactly one of c0, B, or neither (then
    std::optional<double> B;  // Pa  c0^2 = c0Factor g H with H the seeded fluid height, Monaghan 1994)
    double c0Factor = 200;    // -, used only when neither c0 nor B is given
    double alpha = 0.01;      // -, artificial viscosity
    double beta = 0;          // -, artificial viscosity
    ViscosityModel viscosityModel = ViscosityModel::artificial; // artificial (alpha, beta) | laminar (nu)
    double nu = 1e-6; // m^2/s, kinematic viscosity of the laminar model (water: 1e-6)
};

// constant/g
struct Gravity {
    Point3 value{0, -9.81, 0}; // m/s^2
};

enum class EngineChoice { automatic, cpu, cuda };
enum class StartFrom { startTime, latestTime };
enum class WriteFormat { binary, ascii };

// system/controlDict
struct ControlDict {
    EngineChoice engine = EngineChoice::automatic;
    StartFrom startFrom = StartFrom::startTime;
    double endTime = 0; // s
    double deltaT = 0;  // s, initial (and, without adjustTimeStep, fixed) step
    bool adjustTimeStep = true;
    double maxCo = 0.2;       // -, CFL number in (0, 1]
    double maxDeltaT = 1e30;  // s
    double writeInterval = 0; // s of simulated time between writes
    WriteFormat writeFormat = WriteFormat::binary;
    std::optional<long> maxSteps; // -, optional hard limit on steps in this run
    // -, step numbers (counted from the seeded state, step 0) at which the state is also written, beside the
    // writeInterval times: e.g. the seed study's pictures at steps 100 and 250. Sorted, distinct, > 0.
    std::vector<long> writeSteps;
    // Numerical fault detection and the out-of-domain limit (docs/RELIABILITY.md).
    double rhoMinFactor = 0.5; // -, a fluid density below rhoMinFactor * rho0 is a fault, in (0, 1)
    double rhoMaxFactor = 2.0; // -, a fluid density above rhoMaxFactor * rho0 is a fault, > 1
    double minDeltaT = 1e-9;   // s, a time step below this is a fault (must not exceed deltaT)
    // -, stop when more of the initial fluid than this has left the domain
    double maxOutOfDomainFraction = 0.01;
    // s of simulated time between the run-time probe samples (system/probesDict's probes evaluated by sphFoam
    // at the first step end at or after each multiple, run/RunTimeProbes.hpp); 0: none
    double probeInterval = 0;
};

enum class NeighbourSearch { cellList, allPairs };

// system/sphSchemes
struct SphSchemes {
    KernelType kernel = KernelType::gaussian;
    double hOverDx = 1.3; // -, h / dx, >= 1
    NeighbourSearch neighbourSearch = NeighbourSearch::cellList;
    IntegratorType integrator = IntegratorType::predictorCorrector;
    double xsphEpsilon = 0.5;          // -
    double ljD = 0;                    // m^2/s^2; 0 means "5 g H" (Monaghan 1994)
    int ljP1 = 12;                     // -
    int ljP2 = 4;                      // -
    std::optional<double> ljR0;        // m; default: dx
    double verletSkin = 0.05;          // -, GPU neighbour skin as a fraction of the kernel radius
    bool compensatedPositions = false; // gpu.positions: compensated (float + float low part) or float
    BoundaryType boundaryType = BoundaryType::lennardJones; // boundaryForce.type
    double mdbcDeterminantLimit = 1e-3;                     // -, boundaryForce.determinantLimit (mdbc)
    double mdbcKernelSumLimit = 0;                          // -, boundaryForce.kernelSumLimit (mdbc)
    DensityDiffusionType densityDiffusion = DensityDiffusionType::none;
    double densityDiffusionDelta = 0.1; // -, delta of the density diffusion term
};

struct Box {
    std::string name;
    Point3 min{0, 0, 0}; // m
    Point3 max{0, 0, 0}; // m
};

struct BoundaryShape {
    enum class Type { box, polyline };
    // Which way the extra layers of a multi-layer boundary grow from the seeded line or surface: for a
    // polyline to the left or right of the direction from one point to the next; for a box outward or inward.
    enum class LayerSide { left, right, outside, inside };
    std::string name;
    Type type = Type::polyline;
    Box box;                    // for type box: the outline (2D) or the surface (3D) is seeded
    std::vector<Point3> points; // for type polyline (2D only): vertices joined by straight segments
    double spacing = 0;         // m, boundary-particle spacing (also the distance between layers)
    // -, rows of boundary particles (dynamic boundaries need the kernel support, 2h)
    int layers = 1;
    LayerSide layerSide = LayerSide::outside; // box: outside | inside; polyline: left | right (no default)
    bool openTop = false;                     // box only: leave out the top face (y = max), an open tank
};

// system/seedDict
struct SeedDict {
    int dimension = 2;
    double dx = 0;                // m, fluid particle spacing
    Box domain;                   // m, the computational domain (fluid must lie inside)
    std::vector<Box> fluidBlocks; // m
    std::vector<BoundaryShape> boundaries;
    bool hydrostatic = true; // hydrostatic initial pressure P = rho0 g (H - y)
    // boundary particles too (dynamic boundaries), P = rho0 g max(0, H - y)
    bool hydrostaticBoundaries = false;
    std::optional<double> freeSurface; // m, level of the free surface; default: top of the highest block
};

// system/probesDict
struct ProbesDict {
    std::vector<Point3> pressureProbes; // m
    std::vector<double> gaugeX;         // m, x positions of height gauges (2D) ...
    std::vector<Point3> gauges;         // m, (x, y, z) of height gauges; y ignored (3D: x, z used)
};

// system/surgeFrontDict
struct SurgeFrontDict {
    double columnWidth = 0; // m, a in Z = x/a, T = t sqrt(2g/a)
    double originX = 0;     // m, x of the back wall; the front is measured from here
    double floorBand = 0;   // m, particles lower than floorLevel + floorBand count as on the floor; 0 = 2 dx
    double maxGap = 0;      // m, a gap in x larger than this separates splash from the front; 0 = 3 dx
    double minDepth = 0; // m, > 0: the front of the fluid at least this deep above the floor; 0 = any fluid
};

} // namespace sph
