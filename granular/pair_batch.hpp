// focusjet granular: the vectorised Hertz-Mindlin pair kernel (structure-of-arrays batches).
//
// The pair loop (forces.cpp) collects the neighbour-list entries that pass the distance filter
// into a Batch (positions, velocities, history in structure-of-arrays form); batch_lanes()
// evaluates the contact model of contact.hpp on every lane at once (an OpenMP simd loop: GCC
// vectorises it), and the loop then commits the lanes in list order (history, forces,
// dissipation). The arithmetic is the scalar kernel's (contact.hpp: HertzNormal,
// MindlinTangential, EpsdRolling<true>, SjkrCohesion; LIGGGHTS-PUBLIC normal_model_hertz,
// tangential_model_history, rolling_model_epsd2, cohesion_model_sjkr) transcribed operation by
// operation in the same order, with both sides of every branch computed and the result selected
// per lane: IEEE arithmetic is exact per operation and no FMA contraction is allowed
// (pair_batch.cpp is compiled with -ffp-contract=off), so a lane gives bitwise the numbers of the
// scalar kernel. The dissipation increments are returned per lane and added in list order, so
// the totals are bitwise those of the scalar loop too.
//
// A lane the transcription does not cover is flagged (ok = 0) and redone by the scalar kernel at
// commit: not touching (delta <= 0, incl. contacts that end), a grain that left the domain, a
// history restored from a format-1 restart (radius unknown), a zero rolling stiffness.
// Models with JKR cohesion or epsd rolling always take the scalar kernel.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "granular/contact.hpp"

namespace fj::granular {

/// The stored vector (x0, y0, z0) (shear displacement or rolling torque) rotated into the
/// tangent plane of the unit normal n keeping its length, as MindlinTangential::apply and
/// EpsdRolling::apply do, evaluated without branches (both sides computed, selected per lane);
/// returns |x0|^2 [the vector's unit squared].
[[gnu::always_inline]] inline double rotate_into_plane(double x0, double y0, double z0, double nx,
                                                       double ny, double nz, double& x1, double& y1,
                                                       double& z1) {
  const double s2old = x0 * x0 + y0 * y0 + z0 * z0;
  const double sdn = x0 * nx + y0 * ny + z0 * nz;
  const double px = x0 - sdn * nx, py = y0 - sdn * ny, pz = z0 - sdn * nz;
  const double s2new = px * px + py * py + pz * pz;
  const double ssc = std::sqrt(s2old / s2new);
  const bool rot = s2old > 0, rsc = s2new > 0;
  const double pxs = px * ssc, pys = py * ssc, pzs = pz * ssc;
  x1 = rot ? (rsc ? pxs : px) : x0;
  y1 = rot ? (rsc ? pys : py) : y0;
  z1 = rot ? (rsc ? pzs : pz) : z0;
  return s2old;
}

/// A batch of pair contacts in structure-of-arrays form (inputs, then outputs) [SI units].
struct Batch {
  static constexpr int kC = 32;  ///< lanes per batch
  int n = 0;
  std::uint32_t k[kC], i[kC], j[kC];
  std::uint8_t special[kC];  ///< 1: lane goes to the scalar kernel whatever batch_lanes() says
  // geometry and kinematics: d = x_i - x_j, |d|^2, radii, masses, v_i - v_j, w_i, w_j
  alignas(64) double dx[kC], dy[kC], dz[kC], d2[kC], ri[kC], rj[kC], mi[kC], mj[kC];
  alignas(64) double vx[kC], vy[kC], vz[kC], wix[kC], wiy[kC], wiz[kC], wjx[kC], wjy[kC], wjz[kC];
  // material pair: Y*, G*, beta, mu, mu_r, sjkr k
  alignas(64) double Y[kC], G[kC], beta[kC], mu[kC], mur[kC], kc[kC];
  // history in: active (1/0), last radius, shear, rolling torque, cohesion energy, last cohesion
  // force, last overlap. Overwritten by the new history.
  alignas(64) double act[kC], a[kC], sx[kC], sy[kC], sz[kC], rx[kC], ry[kC], rz[kC];
  alignas(64) double ucoh[kC], fprev[kC], delta[kC];
  // the tangential damping force of the last evaluation, overwritten by this evaluation's
  // (ContactState::fdt_prev_N); fn below holds the last normal force on input (fn_N)
  alignas(64) double ptx[kC], pty[kC], ptz[kC];
  // outputs: force on i, torques on i and j, elastic energy, normal force (in: the last one),
  // lane valid (1/0), and
  // the dissipation increments (normal damping, stiffness change tangential, sliding,
  // tangential damping, stiffness change rolling, rolling), in the scalar kernel's order
  alignas(64) double fx[kC], fy[kC], fz[kC], tix[kC], tiy[kC], tiz[kC], tjx[kC], tjy[kC], tjz[kC];
  alignas(64) double eel[kC], fn[kC], ok[kC];
  alignas(64) double dn[kC], dsc1[kC], dsl[kC], dtd[kC], dsc2[kC], drl[kC];
  /// Lane l's material pair (the part of mix() the kernel reads).
  void set_material(int l, const MaterialPair& mp) {
    Y[l] = mp.Y_Pa;
    G[l] = mp.G_Pa;
    beta[l] = mp.beta;
    mu[l] = mp.mu;
    mur[l] = mp.mu_r;
    kc[l] = mp.k_coh_J_per_m3;
  }
};

/// Evaluates lanes [0, b.n) of the batch (see the file comment). kRoll: epsd2 rolling; kCoh:
/// sjkr cohesion; kE: with the energy bookkeeping (elastic energy, the dissipation increments
/// and the history they need; false: only what the forces and springs need, which are bitwise
/// the same either way, since no force depends on the bookkeeping). dt_s: time step.
/// One function of about 170 lines, longer than the others on purpose: its body is the single
/// `omp simd` lane loop, and a split into several loops or calls would spill every lane's
/// intermediate values (geometry, normal, tangential, rolling and cohesion parts) to memory
/// between them.
template <bool kRoll, bool kCoh, bool kE = true>
[[gnu::always_inline]] inline void batch_lanes_impl(Batch& b, double dt_s) {
  const int n = b.n;
#pragma omp simd
  for (int l = 0; l < n; ++l) {
    const double ri = b.ri[l], rj = b.rj[l];
    // geometry (forces.cpp pair loop)
    const double dist = std::sqrt(b.d2[l]);
    const double nx = b.dx[l] / dist, ny = b.dy[l] / dist, nz = b.dz[l] / dist;
    const double delta = ri + rj - dist;
    const double li = ri - 0.5 * delta, lj = rj - 0.5 * delta;
    const double ax = li * b.wix[l] + lj * b.wjx[l], ay = li * b.wiy[l] + lj * b.wjy[l],
                 az = li * b.wiz[l] + lj * b.wjz[l];
    const double vcx = b.vx[l] - (ay * nz - az * ny), vcy = b.vy[l] - (az * nx - ax * nz),
                 vcz = b.vz[l] - (ax * ny - ay * nx);
    // mix(): R*, m*
    const double R = 1.0 / (1.0 / ri + 1.0 / rj);
    const double m = 1.0 / (1.0 / b.mi[l] + 1.0 / b.mj[l]);
    const double Y = b.Y[l], G = b.G[l], beta = b.beta[l];
    // ContactModel::compute
    const bool touch = delta > 0;
    const bool fresh = !(b.act[l] != 0.0);
    const double a_in = b.a[l];
    const double a_old = fresh ? 0.0 : a_in;
    const double a = std::sqrt(R * delta);
    double f_coh = 0.0;
    if constexpr (kCoh) {
      const double dd = ri + rj - delta;
      const double A = (ri + rj - dd) * (dd + ri - rj) * (dd - ri + rj) * (dd + ri + rj);
      const double q = kPi / 4.0 * A / (dd * dd);
      f_coh = -b.kc[l] * (0.0 < q ? q : 0.0);
    }
    const double f_el = 4.0 * Y * a * a * a / (3.0 * R) + f_coh;
    double eel = 8.0 / 15.0 * Y * (delta * delta) * a;
    double ucoh = b.ucoh[l];
    if constexpr (kCoh && kE) {
      const double u_fresh = f_coh * (delta < 0.0 ? 0.0 : delta);
      const double u_cont = ucoh + 0.5 * (f_coh + b.fprev[l]) * (delta - b.delta[l]);
      ucoh = fresh ? u_fresh : u_cont;
      eel += ucoh;
    }
    // ContactModel::last_normal_damping: the last normal force minus the elastic one of a_old
    double fel_old = 0, fdn_old = 0;
    if constexpr (kE) {
      fel_old = 4.0 * Y * a_old * a_old * a_old / (3.0 * R);
      if constexpr (kCoh) fel_old = fel_old + b.fprev[l];
      fdn_old = fresh ? 0.0 : b.fn[l] - fel_old;
    }
    const double vn = vcx * nx + vcy * ny + vcz * nz;
    const double gn = -2.0 * kSqrt56 * beta * std::sqrt(2.0 * Y * a * m);
    const double fn = f_el - gn * vn;
    // exact dashpot work of the last and this damping force (Dissipation in contact.hpp)
    if constexpr (kE) b.dn[l] = -0.5 * dt_s * ((fdn_old + -(gn * vn)) * vn);
    double Fx = fn * nx, Fy = fn * ny, Fz = fn * nz;
    const double fref = std::abs(fn);
    // MindlinTangential::apply
    const double vtx = vcx - vn * nx, vty = vcy - vn * ny, vtz = vcz - vn * nz;
    const double kt = 8.0 * G * a;
    const double s0x = b.sx[l], s0y = b.sy[l], s0z = b.sz[l];
    double s1x, s1y, s1z;
    const double s2old = rotate_into_plane(s0x, s0y, s0z, nx, ny, nz, s1x, s1y, s1z);
    const bool rot = s2old > 0;
    if constexpr (kE) {
      const double dsc1 = 0.5 * (8.0 * G * a_old - kt) * s2old;
      b.dsc1[l] = rot ? dsc1 : 0.0;
    }
    const double shx = s1x + vtx * dt_s, shy = s1y + vty * dt_s, shz = s1z + vtz * dt_s;
    const double fsx = -kt * shx, fsy = -kt * shy, fsz = -kt * shz;
    const double fmax = b.mu[l] * fref;
    const double fs2 = fsx * fsx + fsy * fsy + fsz * fsz;
    const bool slide = fs2 > fmax * fmax;
    const double scale = fmax / std::sqrt(fs2);
    const double slx = shx * scale, sly = shy * scale, slz = shz * scale;
    const double dslide =
        0.5 * kt *
        ((shx - slx) * (s1x + slx) + (shy - sly) * (s1y + sly) + (shz - slz) * (s1z + slz));
    const double gt = -2.0 * kSqrt56 * beta * std::sqrt(kt * m);
    const double sfx = slide ? slx : shx, sfy = slide ? sly : shy, sfz = slide ? slz : shz;
    const double Fsx = Fx + -kt * slx, Fsy = Fy + -kt * sly, Fsz = Fz + -kt * slz;
    const double Fdx = Fx + (fsx - gt * vtx), Fdy = Fy + (fsy - gt * vty),
                 Fdz = Fz + (fsz - gt * vtz);
    Fx = slide ? Fsx : Fdx;
    Fy = slide ? Fsy : Fdy;
    Fz = slide ? Fsz : Fdz;
    // tangential damping force -(gamma_t v_t), 0 while sliding
    const double gvx = gt * vtx, gvy = gt * vty, gvz = gt * vtz;
    const double ctx = slide ? 0.0 : -gvx, cty = slide ? 0.0 : -gvy, ctz = slide ? 0.0 : -gvz;
    if constexpr (kE) {
      b.dsl[l] = slide ? dslide : 0.0;
      b.dtd[l] =
          -0.5 * dt_s * ((b.ptx[l] + ctx) * vcx + (b.pty[l] + cty) * vcy + (b.ptz[l] + ctz) * vcz);
      b.ptx[l] = ctx;
      b.pty[l] = cty;
      b.ptz[l] = ctz;
      eel += 0.5 * kt * (sfx * sfx + sfy * sfy + sfz * sfz);
    }
    b.sx[l] = sfx;
    b.sy[l] = sfy;
    b.sz[l] = sfz;
    // EpsdRolling<true>::apply (roll torque starts at +0, as ContactOutput's)
    double rtx = 0.0, rty = 0.0, rtz = 0.0;
    bool kr_ok = true;
    if constexpr (kE) {
      b.dsc2[l] = 0.0;
      b.drl[l] = 0.0;
    }
    if constexpr (kRoll) {
      const double wrelx = b.wix[l] - b.wjx[l], wrely = b.wiy[l] - b.wjy[l],
                   wrelz = b.wiz[l] - b.wjz[l];
      const double wdn = wrelx * nx + wrely * ny + wrelz * nz;
      const double wrx = wrelx - wdn * nx, wry = wrely - wdn * ny, wrz = wrelz - wdn * nz;
      const double m0x = b.rx[l], m0y = b.ry[l], m0z = b.rz[l];
      double m1x, m1y, m1z;
      const double m2old = rotate_into_plane(m0x, m0y, m0z, nx, ny, nz, m1x, m1y, m1z);
      const bool mrot = m2old > 0;
      const double R2 = R * R;
      const double kr = 8.0 * G * a * R2;
      const double kr_old = 8.0 * G * a_old * R2;
      kr_ok = kr > 0;
      if constexpr (kE) {
        const double dsc2_both = 0.5 * m2old * (kr - kr_old) / (kr_old * kr);
        const double dsc2_old = 0.5 * m2old / kr_old;
        const bool old_ok = kr_old > 0;
        b.dsc2[l] = (mrot & old_ok) ? (kr_ok ? dsc2_both : dsc2_old) : 0.0;
      }
      const double krdt = kr * dt_s;
      const double m2x = m1x - wrx * krdt, m2y = m1y - wry * krdt, m2z = m1z - wrz * krdt;
      const double mmax = b.mur[l] * R * fref;
      const double m2 = m2x * m2x + m2y * m2y + m2z * m2z;
      const bool lim = m2 > mmax * mmax;
      const double rsc2 = mmax / std::sqrt(m2);
      const double m2xs = m2x * rsc2, m2ys = m2y * rsc2, m2zs = m2z * rsc2;
      const double m3x = lim ? m2xs : m2x, m3y = lim ? m2ys : m2y, m3z = lim ? m2zs : m2z;
      if constexpr (kE) {
        const double droll =
            0.5 *
            ((m2x - m3x) * (m1x + m3x) + (m2y - m3y) * (m1y + m3y) + (m2z - m3z) * (m1z + m3z)) /
            kr;
        b.drl[l] = lim ? droll : 0.0;
      }
      rtx = 0.0 + m3x;
      rty = 0.0 + m3y;
      rtz = 0.0 + m3z;
      if constexpr (kE) eel += 0.5 * (m3x * m3x + m3y * m3y + m3z * m3z) / kr;
      b.rx[l] = m3x;
      b.ry[l] = m3y;
      b.rz[l] = m3z;
    }
    // torque lever -l n: tq = n x F
    const double tqx = ny * Fz - nz * Fy, tqy = nz * Fx - nx * Fz, tqz = nx * Fy - ny * Fx;
    b.fx[l] = Fx;
    b.fy[l] = Fy;
    b.fz[l] = Fz;
    b.tix[l] = -li * tqx + rtx;
    b.tiy[l] = -li * tqy + rty;
    b.tiz[l] = -li * tqz + rtz;
    b.tjx[l] = -lj * tqx - rtx;
    b.tjy[l] = -lj * tqy - rty;
    b.tjz[l] = -lj * tqz - rtz;
    if constexpr (kE) {
      b.eel[l] = eel;
      b.fn[l] = fn;
      b.ucoh[l] = ucoh;
      b.fprev[l] = f_coh;
      b.delta[l] = delta;
      b.a[l] = a;
    }
    b.ok[l] = (touch & kr_ok) ? 1.0 : 0.0;
  }
}

// The lane loop per model, compiled in pair_batch.cpp (one clone per instruction set, chosen at
// load time; the clones give bitwise equal results). nn: no rolling, no cohesion; ns: sjkr;
// rn: epsd2; rs: epsd2 + sjkr.
void batch_lanes_nn(Batch& b, double dt_s);
void batch_lanes_ns(Batch& b, double dt_s);
void batch_lanes_rn(Batch& b, double dt_s);
void batch_lanes_rs(Batch& b, double dt_s);
// The same without the energy bookkeeping (SystemParams::energy_tracking = false): forces,
// torques, the springs (sx.., rx..) and ok bitwise as above; the energy outputs (eel, the
// dissipation increments, ptx.., ucoh) are not written and a, fn, delta, fprev are not read.
void batch_lanes_nn_untracked(Batch& b, double dt_s);
void batch_lanes_ns_untracked(Batch& b, double dt_s);
void batch_lanes_rn_untracked(Batch& b, double dt_s);
void batch_lanes_rs_untracked(Batch& b, double dt_s);

}  // namespace fj::granular
