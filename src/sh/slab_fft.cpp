#include "sh/slab_fft.hpp"

#include <algorithm>
#include <cstring>

#include "core/error.hpp"

namespace sh {

Block block_of(int n, int parts, int rank) {
  const int base = n / parts, extra = n % parts;
  Block b;
  b.count = base + (rank < extra ? 1 : 0);
  b.start = rank * base + std::min(rank, extra);
  return b;
}

namespace {

// dst[a * dstride + b] = src[b * sstride + a] for a < na, b < nb, in cache-sized tiles.
void transpose(Complex* dst, std::size_t dstride, const Complex* src, std::size_t sstride, int na, int nb) {
  constexpr int tile = 16;
  for (int a0 = 0; a0 < na; a0 += tile) {
    const int a1 = std::min(na, a0 + tile);
    for (int b0 = 0; b0 < nb; b0 += tile) {
      const int b1 = std::min(nb, b0 + tile);
      for (int a = a0; a < a1; ++a)
        for (int b = b0; b < b1; ++b) dst[std::size_t(a) * dstride + b] = src[std::size_t(b) * sstride + a];
    }
  }
}

fftw_complex* fc(Complex* p) {
  return reinterpret_cast<fftw_complex*>(p);
}
fftw_complex* fc(const Complex* p) {
  return reinterpret_cast<fftw_complex*>(const_cast<Complex*>(p));
}

}  // namespace

SlabFft::SlabFft(MPI_Comm comm, int nx, int ny) : m_comm(comm), m_nx(nx), m_ny(ny) {
  if (nx < 2 || ny < 2 || nx % 2 || ny % 2)
    throw core::Error("SH grid " + std::to_string(nx) + " x " + std::to_string(ny) +
                      ": both counts must be even and >= 2");
  MPI_Comm_size(comm, &m_size);
  MPI_Comm_rank(comm, &m_rank);
  for (int r = 0; r < m_size; ++r) {
    m_all_rows.push_back(block_of(ny, m_size, r));
    m_all_cols.push_back(block_of(nxh(), m_size, r));
  }
  m_rows = m_all_rows[m_rank];
  m_cols = m_all_cols[m_rank];
  // Strides padded to 64 bytes: every row/column starts on the same alignment, so the one plan made on
  // the first row is valid (and does the same arithmetic) for all of them.
  m_rstride = round_up(std::size_t(nx), buffer_alignment / sizeof(double));
  m_cstride = round_up(std::size_t(nxh()), buffer_alignment / sizeof(Complex));
  m_sstride = round_up(std::size_t(ny), buffer_alignment / sizeof(Complex));
  m_real = AlignedBuffer<double>(std::max<std::size_t>(1, std::size_t(m_rows.count)) * m_rstride);
  m_row = AlignedBuffer<double>(m_rstride);
  m_rowc = AlignedBuffer<Complex>(std::max<std::size_t>(1, std::size_t(m_rows.count)) * m_cstride);
  m_colwork = AlignedBuffer<Complex>(std::size_t(kCols) * m_sstride);
  m_colout = AlignedBuffer<Complex>(std::size_t(kCols) * m_sstride);

  if (m_size > 1) {
    m_fwd_counts.resize(m_size);
    m_fwd_displs.resize(m_size);
    m_fwd_rcounts.resize(m_size);
    m_fwd_rdispls.resize(m_size);
    m_bwd_counts.resize(m_size);
    m_bwd_displs.resize(m_size);
    m_bwd_rcounts.resize(m_size);
    m_bwd_rdispls.resize(m_size);
    int fs = 0, fr = 0, bs = 0, br = 0;
    for (int q = 0; q < m_size; ++q) {
      m_fwd_counts[q] = 2 * m_rows.count * m_all_cols[q].count;
      m_fwd_rcounts[q] = 2 * m_all_rows[q].count * m_cols.count;
      m_bwd_counts[q] = 2 * m_cols.count * m_all_rows[q].count;
      m_bwd_rcounts[q] = 2 * m_all_cols[q].count * m_rows.count;
      m_fwd_displs[q] = fs;
      m_fwd_rdispls[q] = fr;
      m_bwd_displs[q] = bs;
      m_bwd_rdispls[q] = br;
      fs += m_fwd_counts[q];
      fr += m_fwd_rcounts[q];
      bs += m_bwd_counts[q];
      br += m_bwd_rcounts[q];
    }
    m_send.resize(std::max(fs, bs) / 2 + 1);
    m_recv.resize(std::max(fr, br) / 2 + 1);
  }

  // Plans on the first row/column of the work arrays (FFTW_ESTIMATE does not touch the arrays).
  AlignedBuffer<Complex> probe(m_sstride);
  m_r2c = fftw_plan_dft_r2c_1d(nx, m_real.data(), fc(m_rowc.data()), FFTW_ESTIMATE);
  m_c2r = fftw_plan_dft_c2r_1d(nx, fc(m_rowc.data()), m_real.data(), FFTW_ESTIMATE);
  // Both column transforms out of place: FFTW's in-place plans for lengths such as 42, 84, 126 buffer
  // through a heap block allocated on every execution (dft-buffered; ~10 % of a 42^2 step in malloc and
  // free), its out-of-place plans of the same lengths do not.
  m_cfwd = fftw_plan_dft_1d(ny, fc(m_colwork.data()), fc(probe.data()), FFTW_FORWARD, FFTW_ESTIMATE);
  m_cbwd = fftw_plan_dft_1d(ny, fc(probe.data()), fc(m_colwork.data()), FFTW_BACKWARD, FFTW_ESTIMATE);
  if (!m_r2c || !m_c2r || !m_cfwd || !m_cbwd) throw core::Error("FFTW planning failed for the SH grid", false);
}

SlabFft::~SlabFft() {
  fftw_destroy_plan(m_r2c);
  fftw_destroy_plan(m_c2r);
  fftw_destroy_plan(m_cfwd);
  fftw_destroy_plan(m_cbwd);
}

// The transposes are fused with the column transforms: a block of kCols columns is gathered into the
// small m_colwork buffer (kept in cache) and transformed out of place into the spectrum, or transformed
// out of the spectrum into it and then scattered, so the spectrum is touched once per direction instead
// of twice (transpose, then a separate c2c pass over the whole field). Same plans, same bits.
void SlabFft::rows_to_columns(Complex* spec, ColumnOp col_op, void* col_ctx) {
  const std::size_t cs = m_sstride;
  // Column ml (block position b) goes into the spectrum, or into m_colout and on to col_op.
  auto dest = [&](int ml, int b) {
    return col_op ? m_colout.data() + std::size_t(b) * cs : spec + std::size_t(ml) * cs;
  };
  auto hand_over = [&](int ml, Complex* col) {
    if (!col_op) return;
    const int m = m_cols.start + ml;
    if (m == 0 || 2 * m == m_nx) make_hermitian(col, m_ny);  // as finish_forward
    col_op(col_ctx, ml, col);
  };
  if (m_size == 1) {
    for (int c0 = 0; c0 < m_cols.count; c0 += kCols) {
      const int nc = std::min(kCols, m_cols.count - c0);
      transpose(m_colwork.data(), cs, m_rowc.data() + c0, m_cstride, nc, m_rows.count);
      for (int b = 0; b < nc; ++b) {
        fftw_execute_dft(m_cfwd, fc(m_colwork.data() + b * cs), fc(dest(c0 + b, b)));
        hand_over(c0 + b, dest(c0 + b, b));
      }
    }
    return;
  }
  for (int q = 0; q < m_size; ++q)
    transpose(m_send.data() + m_fwd_displs[q] / 2, std::size_t(m_rows.count), m_rowc.data() + m_all_cols[q].start,
              m_cstride, m_all_cols[q].count, m_rows.count);
  MPI_Alltoallv(m_send.data(), m_fwd_counts.data(), m_fwd_displs.data(), MPI_DOUBLE, m_recv.data(),
                m_fwd_rcounts.data(), m_fwd_rdispls.data(), MPI_DOUBLE, m_comm);
  for (int ml = 0; ml < m_cols.count; ++ml) {
    for (int p = 0; p < m_size; ++p) {
      const int nr = m_all_rows[p].count;
      std::memcpy(static_cast<void*>(m_colwork.data() + m_all_rows[p].start),
                  m_recv.data() + m_fwd_rdispls[p] / 2 + std::size_t(ml) * nr, sizeof(Complex) * nr);
    }
    fftw_execute_dft(m_cfwd, fc(m_colwork.data()), fc(dest(ml, 0)));
    hand_over(ml, dest(ml, 0));
  }
}

void SlabFft::columns_to_rows(const Complex* spec) {
  const std::size_t cs = m_sstride;
  if (m_size == 1) {
    for (int c0 = 0; c0 < m_cols.count; c0 += kCols) {
      const int nc = std::min(kCols, m_cols.count - c0);
      for (int b = 0; b < nc; ++b)
        fftw_execute_dft(m_cbwd, fc(spec + std::size_t(c0 + b) * cs), fc(m_colwork.data() + b * cs));
      transpose(m_rowc.data() + c0, m_cstride, m_colwork.data(), cs, m_rows.count, nc);
    }
    return;
  }
  for (int ml = 0; ml < m_cols.count; ++ml) {
    fftw_execute_dft(m_cbwd, fc(spec + std::size_t(ml) * cs), fc(m_colwork.data()));
    for (int q = 0; q < m_size; ++q) {
      const int nr = m_all_rows[q].count;
      std::memcpy(static_cast<void*>(m_send.data() + m_bwd_displs[q] / 2 + std::size_t(ml) * nr),
                  m_colwork.data() + m_all_rows[q].start, sizeof(Complex) * nr);
    }
  }
  MPI_Alltoallv(m_send.data(), m_bwd_counts.data(), m_bwd_displs.data(), MPI_DOUBLE, m_recv.data(),
                m_bwd_rcounts.data(), m_bwd_rdispls.data(), MPI_DOUBLE, m_comm);
  for (int p = 0; p < m_size; ++p)
    transpose(m_rowc.data() + m_all_cols[p].start, m_cstride, m_recv.data() + m_bwd_rdispls[p] / 2,
              std::size_t(m_rows.count), m_rows.count, m_all_cols[p].count);
}

// FFTW's new-array execute: `row` has the alignment of m_real's rows (AlignedBuffer, padded stride), as
// the plans require.
void SlabFft::row_r2c(int jl, const double* row) {
  fftw_execute_dft_r2c(m_r2c, const_cast<double*>(row), fc(m_rowc.data() + std::size_t(jl) * m_cstride));
}

void SlabFft::row_c2r(int jl, double* row) {
  fftw_execute_dft_c2r(m_c2r, fc(m_rowc.data() + std::size_t(jl) * m_cstride), row);
}

void SlabFft::finish_forward(Complex* spec) {
  rows_to_columns(spec);
  // The kx = 0 and kx = nx/2 columns are the c2c transforms of real sequences, Hermitian only to
  // rounding. Their anti-Hermitian part is invisible in real space (c2r drops it), so nothing
  // nonlinear controls it, and under a growing mode (L_k > 0) it grows like e^{L t} from 1e-16 until it
  // overflows. Making these columns exactly Hermitian here removes it at the source.
  for (int ml = 0; ml < m_cols.count; ++ml) {
    const int m = m_cols.start + ml;
    if (m == 0 || 2 * m == m_nx) make_hermitian(spec + std::size_t(ml) * m_sstride, m_ny);
  }
}

void SlabFft::forward(Complex* spec) {
  for (int jl = 0; jl < m_rows.count; ++jl) row_r2c(jl, real_row(jl));
  finish_forward(spec);
}

void make_hermitian(Complex* c, int n) {
  c[0] = Complex(c[0].real(), 0.0);
  c[n / 2] = Complex(c[n / 2].real(), 0.0);
  for (int k = 1; k < n / 2; ++k) {
    const Complex h = 0.5 * (c[k] + std::conj(c[n - k]));
    c[k] = h;
    c[n - k] = std::conj(h);
  }
}

void SlabFft::backward(const Complex* spec) {
  columns_to_rows(spec);
  for (int jl = 0; jl < m_rows.count; ++jl) row_c2r(jl, real_row(jl));
}

void SlabFft::round_trip(const Complex* in, Complex* out, RowOp op, void* ctx) {
  columns_to_rows(in);
  row_pass(op, ctx);
  finish_forward(out);
}

void SlabFft::round_trip(const Complex* in, RowOp op, void* ctx, ColumnOp col_op, void* col_ctx) {
  columns_to_rows(in);
  row_pass(op, ctx);
  rows_to_columns(nullptr, col_op, col_ctx);
}

void SlabFft::row_pass(RowOp op, void* ctx) {
  // Row by row (c2r, op, r2c) in the one-row scratch when the local real field would not stay in cache
  // between passes (256 KiB: half an L2 of the machines measured), so the field's 8 bytes per point are
  // neither written back nor read again (1024^2 on 1 rank: 8 MiB less traffic per step than the same
  // loop over m_real's rows; docs/benchmarks.md); below that, each pass over all rows is faster (42^2:
  // the interleaved rows were ~1.5 % slower). Same plans, same bits.
  const std::size_t field_bytes = std::size_t(m_rows.count) * std::size_t(m_nx) * sizeof(double);
  if (field_bytes > (std::size_t(256) << 10)) {
    for (int jl = 0; jl < m_rows.count; ++jl) {
      row_c2r(jl, m_row.data());
      op(ctx, m_row.data(), m_nx);
      row_r2c(jl, m_row.data());
    }
  } else {
    for (int jl = 0; jl < m_rows.count; ++jl) row_c2r(jl, real_row(jl));
    for (int jl = 0; jl < m_rows.count; ++jl) op(ctx, real_row(jl), m_nx);
    for (int jl = 0; jl < m_rows.count; ++jl) row_r2c(jl, real_row(jl));
  }
}

std::vector<double> SlabFft::local_rows() const {
  std::vector<double> out(std::size_t(m_rows.count) * m_nx);
  for (int jl = 0; jl < m_rows.count; ++jl)
    std::memcpy(out.data() + std::size_t(jl) * m_nx, m_real.data() + std::size_t(jl) * m_rstride,
                sizeof(double) * m_nx);
  return out;
}

std::vector<double> SlabFft::gather_real(int root) const {
  const std::vector<double> mine = local_rows();
  std::vector<int> counts(m_size), displs(m_size);
  for (int r = 0; r < m_size; ++r) {
    counts[r] = m_all_rows[r].count * m_nx;
    displs[r] = m_all_rows[r].start * m_nx;
  }
  std::vector<double> all(m_rank == root ? std::size_t(m_nx) * m_ny : 0);
  MPI_Gatherv(mine.data(), int(mine.size()), MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, root,
              m_comm);
  return all;
}

}  // namespace sh
