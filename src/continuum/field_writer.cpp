#include "continuum/field_writer.hpp"

#include <cstdio>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/run_control.hpp"
#include "io/h5file.hpp"
#include "io/provenance.hpp"
#include "io/xdmf.hpp"

namespace continuum {

FieldWriter::FieldWriter(MPI_Comm comm, std::string dir, const core::Config& config)
    : m_comm(comm), m_dir(std::move(dir)), m_config(config) {}

std::string FieldWriter::write(const Solver& solver, const core::Scene& scene, long long cycle) {
  core::create_output_dir(m_comm, m_dir, "fields directory");
  char name[64];
  std::snprintf(name, sizeof name, "fields-%09lld", cycle);
  const std::string h5 = m_dir + "/" + name + ".h5";
  const auto& s = solver.settings();
  Vec nat = solver.create_natural();
  solver.to_natural(nat);
  PetscInt lo, hi;
  core::check_petsc(VecGetOwnershipRange(nat, &lo, &hi), "VecGetOwnershipRange");
  const std::size_t cells = std::size_t(hi - lo) / ndof;
  std::vector<double> f[5];
  for (auto& v : f) v.resize(cells);
  const double* a = nullptr;
  core::check_petsc(VecGetArrayRead(nat, &a), "VecGetArrayRead");
  for (std::size_t c = 0; c < cells; ++c) {
    const Primitive w = to_primitive(a + ndof * c, s.model);
    f[0][c] = a[ndof * c];
    f[1][c] = w.ux;
    f[2][c] = w.uy;
    f[3][c] = w.uz + scene.plate_v(solver.time());  // lab frame
    f[4][c] = w.T;
  }
  core::check_petsc(VecRestoreArrayRead(nat, &a), "VecRestoreArrayRead");
  VecDestroy(&nat);
  const std::vector<std::uint64_t> shape = {std::uint64_t(s.cells[2]), std::uint64_t(s.cells[1]),
                                            std::uint64_t(s.cells[0])};
  {
    io::H5File file = io::H5File::create(m_comm, h5);
    io::write_provenance(file, "continuum", m_config);
    const char* names[5] = {"n", "ux", "uy", "uz", "T"};
    for (int v = 0; v < 5; ++v)
      file.write_range<double>(std::string("/") + names[v], std::span<const double>(f[v]), shape,
                               std::uint64_t(lo) / ndof);
    file.set_attr("/n", "time", solver.time());
    file.set_attr("/n", "cycle", cycle);
    file.set_attr("/n", "plate_z", scene.plate_z(solver.time()));
    file.close();
  }
  io::XdmfGrid3D grid;
  grid.shape = {shape[0], shape[1], shape[2]};
  grid.origin = {0.0, 0.0, scene.plate_z(solver.time())};  // lab frame: the grid starts at the plate
  grid.spacing = {s.model.spacing[0], s.model.spacing[1], s.model.spacing[2]};
  grid.cells = true;
  io::XdmfWriter xw(m_dir + "/" + name + ".xmf", grid);
  xw.add_step(solver.time(), h5,
              {{"density", "/n", 1}, {"ux", "/ux", 1}, {"uy", "/uy", 1}, {"uz", "/uz", 1}, {"temperature", "/T", 1}});
  xw.write(m_comm, false);
  return h5;
}

}  // namespace continuum
