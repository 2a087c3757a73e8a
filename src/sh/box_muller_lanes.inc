// The Box-Muller transform of gaussian.cpp for one vector of word pairs (u, v), written once for every
// instruction set: gaussian.cpp includes this file in three namespaces (scalar, AVX2, AVX-512), each of
// which first defines BM_FN (the function attributes) and the lane types and operations it uses:
//   VF, VI, VM           float lanes, 32-bit integer lanes, a lane mask
//   fset, iset           broadcast constants
//   cvt(VI) -> VF        exact signed integer -> float conversion (|values| <= 2^24)
//   fbits, bitsf         reinterpretations VF <-> VI
//   iadd, isub, iand, ior, ixor, isrl, isll     integer lane operations (shift counts are constants)
//   fmul, fsub, ffma, fsqrt                     IEEE single operations (ffma: one rounding)
//   ge(VF, VF) -> VM, has_bit(VI, bit) -> VM, fsel(VM, a, b), isel(VM, a, b) (a where the mask is set)
// so that every kernel does the same IEEE operations in the same order and gives the same bits.
// No include guard: included once per namespace.
BM_FN void box_muller_lanes(VI u, VI v, VF& z0, VF& z1) {
  // U = (floor(u / 2^8) + 1) 2^-24 = x 2^-24, x = 2^e m, m in [1/sqrt2, sqrt2): ln U = (e - 24) ln2 + ln m.
  const VI xb = fbits(cvt(iadd(isrl(u, 8), iset(1))));
  VI e = isub(isrl(xb, 23), iset(127 + 24));
  VF m = bitsf(ior(iand(xb, iset(0x7fffff)), iset(0x3f800000)));
  const VM big = ge(m, fset(bm_sqrt2));
  m = fsel(big, fmul(m, fset(0.5f)), m);
  e = isel(big, iadd(e, iset(1)), e);
  // ln m = f P(f), f = m - 1, P of degree 8 by Estrin.
  const VF f = fsub(m, fset(1.0f)), f2 = fmul(f, f), f4 = fmul(f2, f2);
  const VF b0 = ffma(ffma(fset(bm_ln[3]), f, fset(bm_ln[2])), f2, ffma(fset(bm_ln[1]), f, fset(bm_ln[0])));
  const VF b1 = ffma(ffma(fset(bm_ln[7]), f, fset(bm_ln[6])), f2, ffma(fset(bm_ln[5]), f, fset(bm_ln[4])));
  const VF p = ffma(ffma(fset(bm_ln[8]), f4, b1), f4, b0);
  const VF ln_u = ffma(cvt(e), fset(bm_ln2), fmul(f, p));
  const VF r = fsqrt(fmul(fset(-2.0f), ln_u));
  // theta = (pi/2) (q + t): t = bits 6-29 of v over 2^24, q = bits 30-31.
  const VF t = fmul(cvt(isrl(isll(v, 2), 8)), fset(0x1.0p-24f));
  const VF t2 = fmul(t, t), t4 = fmul(t2, t2);
  const VF sn = fmul(
      t, ffma(ffma(ffma(fset(bm_sin[4]), t2, fset(bm_sin[3])), t4, ffma(fset(bm_sin[2]), t2, fset(bm_sin[1]))), t2,
              fset(bm_sin[0])));
  const VF cs = ffma(ffma(ffma(fset(bm_cos[5]), t2, fset(bm_cos[4])), t4, ffma(fset(bm_cos[3]), t2, fset(bm_cos[2]))),
                     t4, ffma(fset(bm_cos[1]), t2, fset(bm_cos[0])));
  // Quadrants 1 and 3 swap cos and sin; cos theta < 0 in quadrants 1, 2, sin theta < 0 in 2, 3.
  const VM odd = has_bit(v, 30);
  const VI sign = iset(int(0x80000000u));
  const VF x = bitsf(ixor(fbits(fsel(odd, sn, cs)), iand(ixor(v, isll(v, 1)), sign)));
  const VF y = bitsf(ixor(fbits(fsel(odd, cs, sn)), iand(v, sign)));
  z0 = fmul(r, x);
  z1 = fmul(r, y);
}
