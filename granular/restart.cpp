// focusjet granular: the binary restart files of a DEM system (System::save, System::load):
// particles, walls' prescribed motion, contact history and the neighbour list, so a run continues
// bitwise; the current format and the older ones still read.
#include <array>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

#include "common/error.hpp"
#include "granular/system.hpp"

namespace fj::granular {

namespace {
// The formats, by their magic "FJDEM00<n>": format 1 has no stiffness-change work in ContactState
// (a_m) or Dissipation (stiffness_change); format 2 adds them; format 3 adds the tangential damping
// force of the last evaluation to ContactState (fdt_prev_N: exact dashpot work, see Dissipation);
// format 4 (written) adds a byte after the dissipation, 1 if the energy bookkeeping ran at every
// step (SystemParams::energy_tracking). Formats 1 to 3 are read and converted on load: format 3
// files count as tracked; contacts of formats 1 and 2 restart with fdt_prev_N = 0, so the second
// half step of each sticking contact's last tangential damping work, -F_dt . v_c dt / 2, is not
// counted (the normal one is recovered from the stored fn_N; trajectories are not affected).
constexpr char kMagic[8] = {'F', 'J', 'D', 'E', 'M', '0', '0', '4'};
constexpr char kMagicV3[8] = {'F', 'J', 'D', 'E', 'M', '0', '0', '3'};
constexpr char kMagicV2[8] = {'F', 'J', 'D', 'E', 'M', '0', '0', '2'};
constexpr char kMagicV1[8] = {'F', 'J', 'D', 'E', 'M', '0', '0', '1'};
// the format-1 records, byte for byte as stored in the files
struct ContactStateV1 {
  Vec3 shear_m, roll_torque_Nm;
  double u_coh_J, f_coh_prev_N, delta_m, e_el_J, fn_N;
  std::uint32_t flags;
};
struct WallContactV1 {
  std::uint32_t wall;
  std::uint64_t feature;
  ContactStateV1 s;
};
struct WallSlotsV1 {
  int n;
  std::array<WallContactV1, WallSlots::kCapacity> c;
};
struct DissipationV1 {
  double normal_damping, tangential_damping, sliding, rolling, cohesion;
};
static_assert(sizeof(ContactStateV1) == 96 && sizeof(WallSlotsV1) == 680 &&
              sizeof(DissipationV1) == 40);
// the format-2 records, byte for byte as stored in the files
struct ContactStateV2 {
  Vec3 shear_m, roll_torque_Nm;
  double u_coh_J, f_coh_prev_N, delta_m, e_el_J, fn_N;
  std::uint32_t flags;
  double a_m;
};
struct WallContactV2 {
  std::uint32_t wall;
  std::uint64_t feature;
  ContactStateV2 s;
};
struct WallSlotsV2 {
  int n;
  std::array<WallContactV2, WallSlots::kCapacity> c;
};
static_assert(sizeof(ContactStateV2) == 104 && sizeof(WallSlotsV2) == 728);
// the fields formats 1 and 2 share with format 3
template <class Old>
ContactState from_old(const Old& o) {
  ContactState c;
  c.shear_m = o.shear_m;
  c.roll_torque_Nm = o.roll_torque_Nm;
  c.u_coh_J = o.u_coh_J;
  c.f_coh_prev_N = o.f_coh_prev_N;
  c.delta_m = o.delta_m;
  c.e_el_J = o.e_el_J;
  c.fn_N = o.fn_N;
  c.flags = o.flags;
  return c;
}
ContactState from_v2(const ContactStateV2& o) {
  ContactState c = from_old(o);
  c.a_m = o.a_m;
  return c;
}
ContactState from_v1(const ContactStateV1& o) {
  ContactState c = from_old(o);
  if (c.flags & ContactState::kActive) c.flags |= ContactState::kRadiusUnknown;
  return c;
}
template <class T>
void put(std::ostream& os, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& os, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(os, static_cast<std::uint64_t>(v.size()));
  if (!v.empty())
    os.write(reinterpret_cast<const char*>(v.data()),
             static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& is, T& v) {
  is.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!is) throw std::runtime_error("restart file truncated");
}
template <class T>
void get_vec(std::istream& is, std::vector<T>& v) {
  std::uint64_t n = 0;
  get(is, n);
  if (n > (1ull << 36)) throw std::runtime_error("restart file corrupt (array size)");
  v.resize(n);
  if (n) is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!is) throw std::runtime_error("restart file truncated");
}
}  // namespace

void System::save(const std::filesystem::path& file) const {
  atomic_write(file, [&](std::ostream& os) {
    os.write(kMagic, 8);
    put(os, prm.dt_s);
    put(os, static_cast<std::uint64_t>(materials.size()));
    put(os, static_cast<std::uint64_t>(walls.size()));
    put(os, t_s);
    put(os, steps_);
    put(os, rebuilds_);
    put(os, dangerous_builds_);
    put(os, lost_count_);
    put(os, eng_.dissipated);
    put(os, static_cast<std::uint8_t>(eng_.energy_exact ? 1 : 0));
    put_vec(os, p.id);
    put_vec(os, p.x_m);
    put_vec(os, p.v_m_per_s);
    put_vec(os, p.w_rad_s);
    put_vec(os, p.f_N);
    put_vec(os, p.t_Nm);
    put_vec(os, p.r_m);
    put_vec(os, p.m_kg);
    put_vec(os, p.I_kg_m2);
    put_vec(os, p.mat);
    put_vec(os, p.lost);
    put_vec(os, eng_.nb.start);
    put_vec(os, eng_.nb.j);
    put_vec(os, eng_.nb.hist);
    put_vec(os, eng_.nb.x_ref);
    put_vec(os, eng_.wall_hist);
    put_vec(os, lost_ids_);
  });
}

void System::load(const std::filesystem::path& file) try {
  std::ifstream is(file, std::ios::binary);
  if (!is) throw std::runtime_error("cannot open restart file " + file.string());
  char magic[8];
  is.read(magic, 8);
  const bool v1 = is && std::memcmp(magic, kMagicV1, 8) == 0;
  const bool v2 = is && std::memcmp(magic, kMagicV2, 8) == 0;
  const bool v3 = is && std::memcmp(magic, kMagicV3, 8) == 0;
  if (!is || (!v1 && !v2 && !v3 && std::memcmp(magic, kMagic, 8) != 0))
    throw std::runtime_error(file.string() + ": not a focusjet DEM restart file");
  double dt = 0;
  std::uint64_t nm = 0, nw = 0;
  get(is, dt);
  get(is, nm);
  get(is, nw);
  if (nm != materials.size() || nw != walls.size())
    throw std::runtime_error(file.string() +
                             ": restart does not match this case (materials or walls differ)");
  loaded_dt_s_ = dt;
  get(is, t_s);
  get(is, steps_);
  get(is, rebuilds_);
  get(is, dangerous_builds_);
  get(is, lost_count_);
  if (v1) {
    DissipationV1 d1;
    get(is, d1);
    eng_.dissipated = Dissipation{};
    eng_.dissipated.normal_damping = d1.normal_damping;
    eng_.dissipated.tangential_damping = d1.tangential_damping;
    eng_.dissipated.sliding = d1.sliding;
    eng_.dissipated.rolling = d1.rolling;
    eng_.dissipated.cohesion = d1.cohesion;
  } else {
    get(is, eng_.dissipated);
  }
  std::uint8_t exact = 1;
  if (!v1 && !v2 && !v3) get(is, exact);
  if (exact > 1) throw std::runtime_error(file.string() + ": restart file corrupt (energy flag)");
  if (!exact && prm.energy_tracking)
    throw std::runtime_error(
        file.string() +
        ": the restart was written without the energy bookkeeping (granular.energy_tracking = "
        "false), so its contacts carry no elastic energy or dissipation history; continue it "
        "with energy_tracking = false, or start the run afresh");
  eng_.energy_exact = exact == 1;
  get_vec(is, p.id);
  get_vec(is, p.x_m);
  get_vec(is, p.v_m_per_s);
  get_vec(is, p.w_rad_s);
  get_vec(is, p.f_N);
  get_vec(is, p.t_Nm);
  get_vec(is, p.r_m);
  get_vec(is, p.m_kg);
  get_vec(is, p.I_kg_m2);
  get_vec(is, p.mat);
  get_vec(is, p.lost);
  get_vec(is, eng_.nb.start);
  get_vec(is, eng_.nb.j);
  if (v1) {
    std::vector<ContactStateV1> h1;
    get_vec(is, h1);
    eng_.nb.hist.resize(h1.size());
    for (std::size_t k = 0; k < h1.size(); ++k) eng_.nb.hist[k] = from_v1(h1[k]);
  } else if (v2) {
    std::vector<ContactStateV2> h2;
    get_vec(is, h2);
    eng_.nb.hist.resize(h2.size());
    for (std::size_t k = 0; k < h2.size(); ++k) eng_.nb.hist[k] = from_v2(h2[k]);
  } else {
    get_vec(is, eng_.nb.hist);
  }
  get_vec(is, eng_.nb.x_ref);
  eng_.nb.gap_ref_m.clear();  // (taken from x_ref by the next candidate build)
  if (v1) {
    std::vector<WallSlotsV1> w1;
    get_vec(is, w1);
    eng_.wall_hist.assign(w1.size(), WallSlots{});
    for (std::size_t i = 0; i < w1.size(); ++i) {
      eng_.wall_hist[i].n = w1[i].n;
      for (int k = 0; k < WallSlots::kCapacity; ++k)
        eng_.wall_hist[i].c[k] =
            WallContact{w1[i].c[k].wall, w1[i].c[k].feature, from_v1(w1[i].c[k].s)};
    }
  } else if (v2) {
    std::vector<WallSlotsV2> w2;
    get_vec(is, w2);
    eng_.wall_hist.assign(w2.size(), WallSlots{});
    for (std::size_t i = 0; i < w2.size(); ++i) {
      eng_.wall_hist[i].n = w2[i].n;
      for (int k = 0; k < WallSlots::kCapacity; ++k)
        eng_.wall_hist[i].c[k] =
            WallContact{w2[i].c[k].wall, w2[i].c[k].feature, from_v2(w2[i].c[k].s)};
    }
  } else {
    get_vec(is, eng_.wall_hist);
  }
  get_vec(is, lost_ids_);
  sync_active();
  eng_.near.valid = false;
  restored_ = true;
} catch (const std::exception& e) {  // a truncated or corrupt restart file is bad input
  const std::string m = e.what();
  throw CaseError(m.rfind(file.string(), 0) == 0 ? m : file.string() + ": " + m);
}

}  // namespace fj::granular
