// The peer of `rheocap bench mpi`: Palabos (Debian 12's libplb-dev, 1.5r1)
// on the box rheocap's bench times, run under mpirun like rheocap's own
// ranks.  An N^3 D3Q19 BGK lattice (tau = 1), periodic in x and y, walls
// at z = 0 and z = N - 1 moving at -u and +u along x (Couette, u = 0.01,
// Palabos's local regularized velocity boundary), initialised at rest.
// Two steps touch the memory; then the best of 3 timings of `steps`
// collide-and-stream steps (all ranks, after a barrier).  Prints
//   palabos_mlups <million lattice updates per second>
//   palabos_ranks <P>
// Usage: palabos_couette N STEPS
#include <chrono>
#include <cstdlib>
#include <iostream>

#include "palabos3D.h"
// palabos3D.hh without multiGrid, whose templates do not compile with
// gcc 12 (std::vector::assign from mixed iterators); nothing here uses it
#include <parallelism/headers3D.hh>
#include <latticeBoltzmann/headers3D.hh>
#include <core/headers3D.hh>
#include <basicDynamics/headers3D.hh>
#include <boundaryCondition/headers3D.hh>
#include <io/headers3D.hh>
#include <atomicBlock/headers3D.hh>
#include <multiBlock/headers3D.hh>
#include <algorithm/headers3D.hh>
#include <dataProcessors/headers3D.hh>
#include <coProcessors/headers3D.hh>
#include <core/headers2D.hh>
#include <atomicBlock/headers2D.hh>
#include <multiBlock/headers2D.hh>

using namespace plb;
typedef double T;
#define DESCRIPTOR descriptors::D3Q19Descriptor

int main(int argc, char *argv[]) {
  plbInit(&argc, &argv);
  if (argc != 3) {
    pcout << "usage: palabos_couette N STEPS" << std::endl;
    return 2;
  }
  const plint n = std::atol(argv[1]), steps = std::atol(argv[2]);
  if (n < 4 || steps < 1) {
    pcout << "palabos_couette: N >= 4 and STEPS >= 1" << std::endl;
    return 2;
  }
  const T u = 0.01;
  MultiBlockLattice3D<T, DESCRIPTOR> lattice(n, n, n, new BGKdynamics<T, DESCRIPTOR>(1.0));
  lattice.periodicity().toggle(0, true);
  lattice.periodicity().toggle(1, true);
  OnLatticeBoundaryCondition3D<T, DESCRIPTOR> *bc = createLocalBoundaryCondition3D<T, DESCRIPTOR>();
  const Box3D bottom(0, n - 1, 0, n - 1, 0, 0), top(0, n - 1, 0, n - 1, n - 1, n - 1);
  bc->addVelocityBoundary2N(bottom, lattice);
  bc->addVelocityBoundary2P(top, lattice);
  setBoundaryVelocity(lattice, bottom, Array<T, 3>(-u, 0., 0.));
  setBoundaryVelocity(lattice, top, Array<T, 3>(u, 0., 0.));
  initializeAtEquilibrium(lattice, lattice.getBoundingBox(), (T)1., Array<T, 3>(0., 0., 0.));
  lattice.initialize();
  for (int i = 0; i < 2; i++) lattice.collideAndStream();
  double best = 1e300;
  for (int r = 0; r < 3; r++) {
    global::mpi().barrier();
    const auto t0 = std::chrono::steady_clock::now();
    for (plint i = 0; i < steps; i++) lattice.collideAndStream();
    global::mpi().barrier();
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (t < best) best = t;
  }
  pcout << "palabos_mlups " << (double)n * n * n * steps / best / 1e6 << std::endl;
  pcout << "palabos_ranks " << global::mpi().getSize() << std::endl;
  delete bc;
  return 0;
}
