#pragma once
// Distributed 2D real <-> complex DFT on a slab decomposition, built so that the result does not depend
// on the number of ranks, bit for bit (docs/sh.md, "FFT").
//
// Real space: the ny rows (x fastest) are split in contiguous blocks over the ranks; row jl of this
// rank is global row row_start() + jl, stored at real() + jl * real_stride().
// Spectral space (transposed): the nx/2 + 1 kx columns of the r2c half plane are split in contiguous
// blocks; column ml is global kx index col_start() + ml and holds all ny ky values contiguously at
// spec + ml * spec_stride() (ky index n fastest). The spectrum stays in this layout between steps.
//
// forward():  r2c of every local row (one FFTW_ESTIMATE plan, executed row by row on rows of identical
//             alignment), global transpose (MPI_Alltoallv), c2c of every local column (one plan).
// backward(): the reverse; unnormalised, so backward(forward(f)) = nx ny f.
// The kx = 0 and kx = nx/2 columns of forward()'s output are made exactly Hermitian, as the DFT of real
// data is in exact arithmetic (see forward()).
// Every 1-D transform thus does the same arithmetic whatever the rank count, and the transposes only
// move data. Collective on the communicator; the object owns its buffers and plans (not copyable).
#include <fftw3.h>
#include <mpi.h>

#include <complex>
#include <cstdint>
#include <vector>

#include "sh/aligned_buffer.hpp"

namespace sh {

using Complex = std::complex<double>;

// Contiguous block of `n` items owned by `rank` of `parts` (the first n % parts ranks get one more).
struct Block {
  int start = 0, count = 0;
};
Block block_of(int n, int parts, int rank);

// Projects a column of n (even) values onto c[n - k] = conj(c[k]) (c[0], c[n/2] real).
void make_hermitian(Complex* c, int n);

class SlabFft {
 public:
  SlabFft(MPI_Comm comm, int nx, int ny);
  ~SlabFft();
  SlabFft(const SlabFft&) = delete;
  SlabFft& operator=(const SlabFft&) = delete;

  MPI_Comm comm() const { return m_comm; }
  int nx() const { return m_nx; }
  int ny() const { return m_ny; }
  int nxh() const { return m_nx / 2 + 1; }
  int row_start() const { return m_rows.start; }
  int rows() const { return m_rows.count; }
  int col_start() const { return m_cols.start; }
  int cols() const { return m_cols.count; }
  std::size_t real_stride() const { return m_rstride; }
  std::size_t spec_stride() const { return m_sstride; }
  std::size_t spec_size() const { return std::size_t(m_cols.count) * m_sstride; }  // complex values

  // The real-space work array: input of forward(), output of backward().
  double* real() { return m_real.data(); }
  const double* real() const { return m_real.data(); }
  // A zeroed spectrum array of this rank's layout, aligned as forward()/backward() require.
  AlignedBuffer<Complex> make_spectrum() const { return AlignedBuffer<Complex>(spec_size()); }

  void forward(Complex* spec);         // spec = DFT(real()); real() is preserved
  void backward(const Complex* spec);  // real() = unnormalised inverse DFT(spec); spec is preserved
  // out = DFT(op(unnormalised inverse DFT(in))) with op applied to each real row (x fastest, nx values):
  // backward(in), op on every row of real(), forward(out), with the same bits; on a local field too
  // large for the cache, row by row (c2r, op, r2c while the row is in cache, in a one-row scratch of
  // real()'s alignment, so the real field is not touched at all) instead of three passes over the whole
  // real field. real() is left undefined. in and out may be the same array.
  using RowOp = void (*)(void* ctx, double* row, int nx);
  void round_trip(const Complex* in, Complex* out, RowOp op, void* ctx);
  // The same, but each column of the result (local column ml, ny values, the kx = 0 and nx/2 columns
  // made Hermitian as forward() does) is handed to col_op(col_ctx, ml, column) in a small buffer while
  // it is in cache, in increasing ml, instead of being stored: the caller consumes the transform column
  // by column (the SH update), so the result never goes through memory. `in` may be written by col_op
  // for the columns already handed over (it is not read again).
  using ColumnOp = void (*)(void* ctx, int ml, const Complex* column);
  void round_trip(const Complex* in, RowOp op, void* ctx, ColumnOp col_op, void* col_ctx);

  // The local real rows packed without padding (rows() * nx values, x fastest), and the whole field
  // gathered in natural order on rank `root` (empty elsewhere).
  std::vector<double> local_rows() const;
  std::vector<double> gather_real(int root = 0) const;

 private:
  // m_rowc -> spec: transpose and column c2c; with col_op, each column instead into m_colout, made
  // Hermitian where kx = 0 or nx/2, and handed to col_op (spec unused)
  void rows_to_columns(Complex* spec, ColumnOp col_op = nullptr, void* col_ctx = nullptr);
  void row_pass(RowOp op, void* ctx);         // m_rowc -> op on every real row -> m_rowc
  void columns_to_rows(const Complex* spec);  // spec -> m_rowc: column c2c and transpose
  void row_r2c(int jl, const double* row);    // real row (m_real's alignment) -> m_rowc row jl
  void row_c2r(int jl, double* row);          // m_rowc row jl -> real row
  void finish_forward(Complex* spec);         // m_rowc -> spec: transpose, column c2c, Hermitian columns
  double* real_row(int jl) { return m_real.data() + std::size_t(jl) * m_rstride; }

  MPI_Comm m_comm;
  int m_size = 1, m_rank = 0;
  int m_nx, m_ny;
  Block m_rows, m_cols;
  std::vector<Block> m_all_rows, m_all_cols;
  std::size_t m_rstride, m_cstride, m_sstride;
  AlignedBuffer<double> m_real;      // rows x rstride
  AlignedBuffer<double> m_row;       // rstride: the row-by-row pass's one row
  AlignedBuffer<Complex> m_rowc;     // rows x cstride: r2c output / c2r input
  static constexpr int kCols = 8;    // columns per block of the fused transpose + column c2c
  AlignedBuffer<Complex> m_colwork;  // kCols x sstride: the column transforms' out-of-place side
  AlignedBuffer<Complex> m_colout;   // kCols x sstride: forward columns handed to a ColumnOp
  std::vector<Complex> m_send, m_recv;
  std::vector<int> m_fwd_counts, m_fwd_displs, m_bwd_counts, m_bwd_displs;  // in doubles
  std::vector<int> m_fwd_rcounts, m_fwd_rdispls, m_bwd_rcounts, m_bwd_rdispls;
  fftw_plan m_r2c = nullptr, m_c2r = nullptr, m_cfwd = nullptr, m_cbwd = nullptr;
};

}  // namespace sh
