// Writes legacy VTK files of a small, known particle set for the read-back test (tests/e2e/vtk_readback.sh):
//   <outDir>/sample2d_binary.vtk, sample2d_ascii.vtk, sample3d_binary.vtk, sample3d_ascii.vtk
// Particle i of n = 7 (tests/e2e/read_vtk.py recomputes the same values):
//   x = 0.5 + 0.25 i, y = 1 - 0.125 i, z = 0.1 i (3D);  v = (i, -0.5 i, 0.25 i (3D))
//   rho = 1000 + 2 i, e = 0.01 i, kind = i % 2, id = 1000 + 3 i;  Tait: rho0 1000, B 1e5, gamma 7
#include "core/Error.hpp"
#include "io/VtkWriter.hpp"

#include <iostream>

namespace {

constexpr int kCount = 7;

template <int D> sph::ParticleSet<D> sample() {
    sph::ParticleSet<D> ps;
    ps.resize(kCount);
    for (int i = 0; i < kCount; ++i) {
        const std::size_t p = std::size_t(i);
        ps.x[0][p] = 0.5 + 0.25 * i;
        ps.x[1][p] = 1 - 0.125 * i;
        ps.v[0][p] = i;
        ps.v[1][p] = -0.5 * i;
        if constexpr (D == 3) {
            ps.x[2][p] = 0.1 * i;
            ps.v[2][p] = 0.25 * i;
        }
        ps.rho[p] = 1000 + 2 * i;
        ps.e[p] = 0.01 * i;
        ps.m[p] = 1;
        ps.kind[p] = i % 2 ? sph::ParticleKind::boundary : sph::ParticleKind::fluid;
        ps.id[p] = 1000 + 3 * i;
    }
    return ps;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "Usage: writeVtkSample OUTDIR\n";
        return 2;
    }
    try {
        const std::filesystem::path dir = argv[1];
        const sph::TaitParams<double> eos{1000, 1e5, 7, 26.457513110645905};
        sph::writeVtk<2>(dir / "sample2d_binary.vtk", sample<2>(), eos, sph::WriteFormat::binary, 0.05);
        sph::writeVtk<2>(dir / "sample2d_ascii.vtk", sample<2>(), eos, sph::WriteFormat::ascii, 0.05);
        sph::writeVtk<3>(dir / "sample3d_binary.vtk", sample<3>(), eos, sph::WriteFormat::binary, 0.05);
        sph::writeVtk<3>(dir / "sample3d_ascii.vtk", sample<3>(), eos, sph::WriteFormat::ascii, 0.05);
    } catch (const std::exception& e) {
        std::cerr << "--> sphFoam FATAL ERROR: " << e.what() << '\n';
        return 1;
    }
    return 0;
}
