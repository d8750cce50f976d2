// The CPU engine's mDBC loop (English et al. 2022; the physics is in physics/Mdbc.hpp): before every rate
// evaluation each boundary particle takes the density extrapolated from the fluid at its ghost node.
#include "core/Error.hpp"
#include "engines/cpu/CpuEngine.hpp"
#include "physics/Mdbc.hpp"
#include <algorithm>
#include <fmt/format.h>

namespace sph {

// -parallel with mDBC: the solver widens the halo by the largest ghost offset, so the fluid in reach of an
// owned boundary particle's ghost is owned or in the halo; each rank sets its own boundary particles'
// densities, and refreshAgain hands them to the other ranks' halo copies before the rates are evaluated.
template <int D> void CpuEngine<D>::setHaloExchange(HaloExchange<D>* h) {
    halo_ = h;
}

template <int D> void CpuEngine<D>::setupMdbc() {
    mdbcBound_.clear();
    ghost_.clear();
    if (s_.params.boundary != BoundaryType::mdbc)
        return;
    if (!s_.ghosts)
        throw Error(
            "boundaryForce type mdbc: the cpu engine was given no ghost nodes of the boundary particles");
    for (std::size_t i = 0; i < ps_.size(); ++i) {
        if (ps_.kind[i] != ParticleKind::boundary)
            continue;
        const Vec<D, double>* g = s_.ghosts->find(ps_.id[i]);
        if (!g)
            throw Error(
                fmt::format("boundaryForce type mdbc: boundary particle id {} has no ghost node", ps_.id[i]));
        mdbcBound_.push_back(std::uint32_t(i));
        ghost_.push_back(*g);
    }
}

template <int D> void CpuEngine<D>::updateMdbcDensity() {
    const auto& prm = s_.params;
    const KernelParams<double>& k = prm.kernel;
    // The fluid binned into cells a hair wider than the kernel radius (as NeighbourList does), by a stable
    // counting sort, so each cell lists its particles in index order and every ghost's sum runs in a fixed
    // order whatever the thread count.
    const CellGrid<D, double> grid =
        makeCellGrid<D, double>(s_.meta.domainMin.data(), s_.meta.domainMax.data(), k.radius * (1 + 1e-9));
    // The fluid in id order: the owned fluid (in id order since the migration) merged with the halo's, so
    // that each cell lists its fluid as the serial run's (id-ordered) state does and the sums are its bits.
    const std::vector<std::uint32_t>* fluid = &fluid_;
    if (halo_) {
        std::vector<std::uint32_t>& haloFluid = haloFluid_; // kept: this runs before every evaluation
        haloFluid.clear();
        for (std::size_t i = owned_; i < ps_.size(); ++i)
            if (ps_.kind[i] == ParticleKind::fluid)
                haloFluid.push_back(std::uint32_t(i));
        const auto byId = [&](std::uint32_t a, std::uint32_t b) { return ps_.id[a] < ps_.id[b]; };
        std::sort(haloFluid.begin(), haloFluid.end(), byId);
        ghostFluid_.resize(fluid_.size() + haloFluid.size());
        std::merge(fluid_.begin(), fluid_.end(), haloFluid.begin(), haloFluid.end(), ghostFluid_.begin(),
                   byId);
        fluid = &ghostFluid_;
    }
    const std::size_t nc = std::size_t(grid.numCells()), nf = fluid->size();
    fluidCell_.resize(nf);
#pragma omp parallel for schedule(static)
    for (std::size_t f = 0; f < nf; ++f) {
        Vec<D, double> p;
        for (int a = 0; a < D; ++a)
            p[a] = ps_.x[a][(*fluid)[f]];
        fluidCell_[f] = std::uint32_t(grid.cellOf(p));
    }
    fluidCellStart_.assign(nc + 1, 0);
    for (std::size_t f = 0; f < nf; ++f)
        ++fluidCellStart_[fluidCell_[f] + 1];
    for (std::size_t c = 0; c < nc; ++c)
        fluidCellStart_[c + 1] += fluidCellStart_[c];
    fluidSorted_.resize(nf);
    {
        std::vector<std::uint32_t> cursor(fluidCellStart_.begin(), fluidCellStart_.end() - 1);
        for (std::size_t f = 0; f < nf; ++f)
            fluidSorted_[cursor[fluidCell_[f]]++] = (*fluid)[f];
    }
    const std::size_t nb = mdbcBound_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < nb; ++b) {
        const Vec<D, double>& xg = ghost_[b];
        int ci[D], lo[D], hi[D], c[D];
        for (int a = 0; a < D; ++a) {
            ci[a] = grid.coord(xg[a], a); // clamped: a ghost outside the grid still finds the fluid in reach
            lo[a] = ci[a] > 0 ? ci[a] - 1 : 0;
            hi[a] = ci[a] + 1 < grid.dims[a] ? ci[a] + 1 : grid.dims[a] - 1;
        }
        GhostMoments<D, double> acc{};
        auto visitCell = [&]() {
            const int cell = grid.linear(c);
            for (std::uint32_t s = fluidCellStart_[cell]; s < fluidCellStart_[cell + 1]; ++s) {
                const std::uint32_t j = fluidSorted_[s];
                Vec<D, double> xj;
                for (int a = 0; a < D; ++a)
                    xj[a] = ps_.x[a][j];
                accumulateGhostMoments(k, xg, xj, ps_.m[j], ps_.rho[j], acc);
            }
        };
        // The cells in x-fastest order (the order of their linear index)
        if constexpr (D == 2) {
            for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
                    visitCell();
        } else {
            for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
                for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
                    for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0])
                        visitCell();
        }
        const std::uint32_t i = mdbcBound_[b];
        Vec<D, double> xb;
        for (int a = 0; a < D; ++a)
            xb[a] = ps_.x[a][i];
        ps_.rho[i] = mdbcBoundaryDensity(acc, xg, xb, prm.mdbc);
    }
}

template void CpuEngine<2>::setHaloExchange(HaloExchange<2>*);
template void CpuEngine<3>::setHaloExchange(HaloExchange<3>*);
template void CpuEngine<2>::setupMdbc();
template void CpuEngine<3>::setupMdbc();
template void CpuEngine<2>::updateMdbcDensity();
template void CpuEngine<3>::updateMdbcDensity();

} // namespace sph
