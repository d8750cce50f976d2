#pragma once
// The device-side view of the CUDA engine's arrays, passed by value to every kernel (one struct instead of
// long pointer lists). Arrays are in cell-sorted order; `slot` maps each entry back to the particle's index
// in the host set given to setState, with bit 31 marking boundary particles and bit 30 the halo copies of
// another rank's particles (sphFoam -parallel), which are read as neighbours but never integrated.
#include "engines/cuda/StepControl.hpp"
#include "neighbours/CellGrid.hpp"
#include "physics/SphParams.hpp"
#include <cstdint>
#include <cuda_runtime.h>
#include <type_traits>

namespace sph::cuda {

constexpr std::uint32_t kBoundaryBit = 0x80000000u;
constexpr std::uint32_t kHaloBit = 0x40000000u;
constexpr std::uint32_t kSlotIndexMask = ~(kBoundaryBit | kHaloBit);

// The cell table is two-level (CellSortKernels.cuh): cells are grouped in tiles of kCellTile, each cell holds
// the 16-bit offset of its first entry from its tile's first entry, and each tile its 32-bit first entry.
// Half the bytes of one 32-bit start per cell, which pays for cells split in two along x (v20) within issue
// 3's 128 B per particle. A tile holds at most 65535 particles (kFaultCellOverflow otherwise): 64 a cell on
// average, where a fluid at rest puts ~1 to 2 (particles far denser than that have blown up).
constexpr int kCellTileShift = 10;
constexpr int kCellTile = 1 << kCellTileShift;
// At most 2^30 cells (a 2 GiB table; wider cells beyond): at 2^28, the cap until v20, the 62.6M-particle 3D
// memory run had its cells widened (x 1.25 per axis) once split along x. Cell indices stay ints.
constexpr long long kMaxCells = 1ll << 30;

// The neighbour list of the one-thread force kernel (CudaNeighbourList.cu): built at every cell sort, it
// holds for each particle the entries within the sort's reach plus skin, in the cell traversal's order.
// Entry k of particle i is at entries[k * stride + i], so a warp's 32 particles read 128 contiguous bytes per
// k. count[i] > capacity marks a particle whose list did not fit: the force kernel walks its cells instead.
struct NeighbourListView {
    std::uint32_t* entries = nullptr; // null: no list, every particle walks its cells
    std::uint32_t* count = nullptr;
    std::uint32_t capacity = 0;
    std::uint32_t stride = 0;
};

// The low parts of the float positions (core/CompensatedSum.hpp): x, y in 2D, x, y, z (w unused) in 3D.
template <int D> using PosLo = std::conditional_t<D == 2, float2, float4>;

template <int D> struct DeviceView {
    int n;
    float4* A; // x, y, z, rho - rho0 (the deviation: Kinematics in physics/Integrators.hpp says why)
    float4* B; // vx, vy, vz, P/rho^2
    float* e;  // specific internal energy
    // m: the positions' low parts, x = A.xyz + xlo exactly (compensated update, v16); null (the plain float
    // update) unless the case asks for `gpu.positions: compensated` or SPHFOAM_COMPENSATED_POSITIONS=1
    PosLo<D>* xlo;
    std::uint32_t* slot;
    float4* Ra;    // rates: dv/dt (xyz), drho/dt
    float4* Rb;    // rates: XSPH correction (xyz), de/dt
    float4* RaOld; // leapfrog: rates at the start of the step
    float4* RbOld;
    float4* A0;    // predictor-corrector and symplectic: x, rho - rho0 at the start of the step
    float4* V0;    // predictor-corrector and symplectic: v, e at the start of the step
    float4* ghost; // mDBC: the ghost node of each boundary particle in setState order (index slot without
                   // kBoundaryBit; CudaMdbc.cu); null for other boundary models
    // numCells + 1 entries (the last: n), rounded up to an even count: each cell's first entry less its
    // tile's
    std::uint16_t* cellOffset;
    std::uint32_t* cellTileStart; // each tile's first entry (cellBegin in CellTraversal.cuh)
    CellGrid<D, float> grid;
    int cellsPerReach; // R: cells are (reach + skin) / R wide along y, z and the stencil is 2R + 1 cells
                       // there
    int splitX;        // cells are split in splitX along x: the stencil is 2 R splitX + 1 cells along x
    int clipRows;      // 1: visit only the stencil rows within reach, clipped (CellTraversal.cuh)
    float massFluid, massBoundary;
    NeighbourListView list;
    // -parallel, halo overlap (CudaHaloOverlap.cu): forcePass 0 makes the force kernels compute only the
    // entries with edge[i] == 0 (no halo particle within reach until the next full refresh), 1 only the
    // others; -1 (every serial launch) computes every entry and reads no flag.
    const std::uint8_t* edge = nullptr;
    int forcePass = -1;
    SphParams<D, float> prm;
    StepSettings step;
    Control* ctrl;
};

} // namespace sph::cuda
