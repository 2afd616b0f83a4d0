// Hertz normal force with Tsuji damping and Mindlin tangential spring
// (contact/normal/NormalHertz.hpp, damping/DampingTsuji.hpp,
// tangential/TangentialMindlin.hpp) against analytic values: Hertz's contact
// time and largest overlap of a head-on impact (Johnson, Contact Mechanics,
// 1985, sec. 11.4), e from Tsuji's damping, Mindlin's k_t = 8 G* sqrt(R*
// delta); and a pile that runs in a scene, bit for bit on 1 and 2 threads.
#include "contact/ContactLaw.hpp"
#include "contact/damping/DampingTsuji.hpp"
#include "contact/normal/NormalHertz.hpp"
#include "contact/tangential/TangentialMindlin.hpp"
#include "core/Error.hpp"
#include "scene/Build.hpp"

#include <fmt/core.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace hf {
namespace {

constexpr double kPi = std::numbers::pi;
// The grains: d = 1 mm, rho = 2500 kg/m^3, E = 50 MPa, nu = 0.3, G = E / 2.6.
constexpr double kR = 5e-4, kRho = 2500, kE = 5e7, kNu = 0.3, kG = kE / 2.6;

std::string material(const char* name, double e, double nu, double g) {
  return fmt::format("[[materials]]\nname = \"{}\"\ndensity = {}\nyoungs_modulus = {}\n"
                     "poisson_ratio = {}\nshear_modulus = {:.17g}\n",
                     name, kRho, e, nu, g);
}
std::string materials() {
  return material("g", kE, kNu, kG);
}

// Two equal grains head-on at relative speed v [m/s], surfaces 1 um apart,
// 2000 steps per Hertz contact time at v, no gravity; of materials a and b
// (given by `mats`).
std::string head_on(double v, double e, const std::string& mats = materials(), const char* a = "g",
                    const char* b = "g") {
  return fmt::format("[time]\nduration = {}\nsteps_per_collision = 2000\n"
                     "[gravity]\nvector = [0.0, 0.0, 0.0]\n{}"
                     "[contact]\nnormal = \"hertz\"\nrestitution = {}\nimpact_speed = {}\n"
                     "[[particles]]\nposition = [{:.17g}, 0.0, 0.0]\nvelocity = [{}, 0.0, 0.0]\n"
                     "radius = {}\nmaterial = \"{}\"\n"
                     "[[particles]]\nposition = [{:.17g}, 0.0, 0.0]\nvelocity = [{}, 0.0, 0.0]\n"
                     "radius = {}\nmaterial = \"{}\"\n",
                     1e-6 / v + 5e-4 * std::pow(v, -0.2), mats, e, v, -(kR + 5e-7), v / 2, kR, a,
                     kR + 5e-7, -v / 2, kR, b);
}

struct Impact {
  double max_overlap = 0; // [m]
  double duration = 0;    // [s], crossings interpolated
  double restitution = 0; // v_out / v_in
};

Impact collide(const std::string& scene, double v) {
  BuiltScene b = build(load_scene_text(scene, "head_on.toml"));
  Simulation& sim = *b.sim;
  const ParticleStore& s = sim.particles();
  const auto overlap = [&] { return 2 * kR - std::fabs(s.x[1] - s.x[0]); };
  Impact out;
  double before = overlap(), t_in = -1;
  for (std::int64_t k = 0; k < b.derived.steps; ++k) {
    sim.step(1);
    const double now = overlap(), t = sim.time();
    out.max_overlap = std::max(out.max_overlap, now);
    const double crossing = t - sim.dt() * now / (now - before); // where overlap = 0
    if (before <= 0 && now > 0) t_in = crossing;
    if (before > 0 && now <= 0 && t_in >= 0) out.duration = crossing - t_in;
    before = now;
  }
  out.restitution = (s.vx[1] - s.vx[0]) / v;
  return out;
}

TEST(HertzMindlin, HeadOnImpactHasJohnsonsContactTimeAndLargestOverlap) {
  const double v = 1.0; // [m/s]
  const double m = 4.0 / 3.0 * kPi * kR * kR * kR * kRho;
  const double m_eff = m / 2, r_eff = kR / 2;       // [kg], [m]
  const double e_star = kE / (2 * (1 - kNu * kNu)); // [Pa], Johnson eq. 4.22
  // Johnson eq. 11.23-11.24: delta_max = (15 m* v^2 / (16 E* R*^(1/2)))^(2/5),
  // t_c = 2.94 delta_max / v (the 2.94 as the integral, 2 sqrt(pi) G(7/5)/G(9/10)).
  const double delta_max = std::pow(15 * m_eff * v * v / (16 * e_star * std::sqrt(r_eff)), 0.4);
  const double t_c = 2 * std::sqrt(kPi) * std::tgamma(1.4) / std::tgamma(0.9) * delta_max / v;
  const Impact i = collide(head_on(v, 1.0), v);
  EXPECT_NEAR(i.max_overlap / delta_max, 1.0, 1e-4);
  EXPECT_NEAR(i.duration / t_c, 1.0, 1e-3); // 2000 steps per t_c
  EXPECT_NEAR(i.restitution, 1.0, 1e-4);
}

// The law in float ([numerics] precision = "mixed", docs/precision.md): each
// step's force is within a few float roundings (u = 2^-24) of double's, and
// the overlap keeps float's relative precision however small it is (it is
// formed from S^2 - r^2 in double), so the impact's largest overlap and e stay
// within 20 u of double's over its 2000 steps, and Johnson's values within
// the double test's bounds. An overlap R_lo + R_hi - r formed in float would
// miss by about u (2R / delta_max) = 7e-6 here.
TEST(HertzMindlin, TheFloatLawKeepsTheHeadOnImpactWithinFloatRoundingOfDouble) {
  constexpr double u = 0x1p-24;
  for (double e : {1.0, 0.6}) {
    const Impact d = collide(head_on(1.0, e), 1.0);
    const Impact m = collide(head_on(1.0, e) + "[numerics]\nprecision = \"mixed\"\n", 1.0);
    std::printf("e = %g: float law against double: overlap %.2e, duration %.2e, e %.2e\n", e,
                m.max_overlap / d.max_overlap - 1, m.duration / d.duration - 1,
                m.restitution / d.restitution - 1);
    EXPECT_NEAR(m.max_overlap / d.max_overlap, 1.0, 20 * u) << "e = " << e;
    EXPECT_NEAR(m.restitution / d.restitution, 1.0, 20 * u) << "e = " << e;
    EXPECT_NEAR(m.duration / d.duration, 1.0, 20 * u) << "e = " << e;
    EXPECT_NE(m.max_overlap, d.max_overlap) << "the precision was not switched";
  }
}

TEST(HertzMindlin, TsujiDampingGivesTheRestitutionAskedAtAnySpeed) {
  for (double e : {0.3, 0.6, 0.9})
    for (double v : {0.2, 2.0}) {
      const Impact i = collide(head_on(v, e), v);
      EXPECT_NEAR(i.restitution / e, 1.0, 0.01) << "e = " << e << ", v = " << v;
    }
}

// A soft grain (E = 20 MPa, nu = 0.25) on a hard one (E = 200 MPa, nu =
// 0.35): E* = 1 / ((1 - nu_1^2)/E_1 + (1 - nu_2^2)/E_2) (Johnson eq. 4.22),
// so the pair's contact time and overlap are Johnson's with that E*, and e
// is still the one asked.
TEST(HertzMindlin, TwoMaterialsCombineTheirModuliAsJohnsonSays) {
  const double e1 = 2e7, nu1 = 0.25, e2 = 2e8, nu2 = 0.35, v = 1.0;
  const std::string mats =
      material("soft", e1, nu1, e1 / 2.5) + material("hard", e2, nu2, e2 / 2.7);
  const double m = 4.0 / 3.0 * kPi * kR * kR * kR * kRho;
  const double e_star = 1 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
  const double delta_max = std::pow(15 * (m / 2) * v * v / (16 * e_star * std::sqrt(kR / 2)), 0.4);
  const double t_c = 2 * std::sqrt(kPi) * std::tgamma(1.4) / std::tgamma(0.9) * delta_max / v;
  const Impact i = collide(head_on(v, 1.0, mats, "soft", "hard"), v);
  EXPECT_NEAR(i.max_overlap / delta_max, 1.0, 1e-4);
  EXPECT_NEAR(i.duration / t_c, 1.0, 1e-3);
  EXPECT_NEAR(collide(head_on(v, 0.5, mats, "soft", "hard"), v).restitution / 0.5, 1.0, 0.01);
}

// The restitution of Tsuji's law by integrating its dimensionless contact
// (NormalHertz::damping_from_restitution) with RK4: the closed form alpha(e)
// gives back e.
double integrated_restitution(double alpha) {
  const double h = 2e-5;
  const auto accel = [alpha](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -std::pow(xp, 1.5) - alpha * std::pow(xp, 0.25) * v;
  };
  double x = 0, v = 1;
  for (int step = 1; step < 10'000'000; ++step) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + h / 2 * k1v, k2v = accel(x + h / 2 * k1x, v + h / 2 * k1v);
    const double k3x = v + h / 2 * k2v, k3v = accel(x + h / 2 * k2x, v + h / 2 * k2v);
    const double k4x = v + h * k3v, k4v = accel(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0 && step > 1) return -(v + x / (x - xn) * (vn - v));
    x = xn;
    v = vn;
  }
  return NAN;
}

TEST(HertzMindlin, TsujisAlphaGivesBackItsRestitutionWhenTheContactIsIntegrated) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 0.99})
    EXPECT_NEAR(integrated_restitution(NormalHertz::damping_from_restitution(e)), e, 1e-6) << e;
}

// One contact of the law, at overlap delta with a tangential slide of speed
// v_t over one step dt: F_t = -k_t v_t dt, k_t = 8 G* sqrt(R* delta).
TEST(HertzMindlin, MindlinsTangentialStiffnessAndItsCoulombCap) {
  using Law = ContactLaw<NormalHertz, DampingTsuji, TangentialMindlin>;
  ContactInputs in;
  for (auto [key, value] : {std::pair{"youngs_modulus", kE},
                            {"poisson_ratio", kNu},
                            {"shear_modulus", kG},
                            {"impact_speed", 1.0},
                            {"restitution", 1.0},
                            {"mu", 0.5},
                            {"tangential_damping_ratio", 0.0}})
    in.set(key, value);
  const Law::Params p = Law::make(in);
  ContactGeom g{};
  g.nx = 1;
  g.delta = 1e-5;
  g.r_eff = kR / 2;
  g.m_eff = 1e-6;
  g.dt = 1e-7;
  g.vty = 1e-3; // [m/s]: xi = 1e-10 m, far below the cap
  double xi[3] = {0, 0, 0};
  ContactForce f{};
  Law::evaluate(g, p, xi, f);
  const double g_star = kG / (2 * (2 - kNu)); // Mindlin 1949, one material
  const double k_t = 8 * g_star * std::sqrt(g.r_eff * g.delta);
  EXPECT_NEAR(f.fy / (-k_t * g.vty * g.dt), 1.0, 1e-12);
  const double f_n = 4.0 / 3.0 * kE / (2 * (1 - kNu * kNu)) * std::sqrt(g.r_eff) *
                     std::pow(g.delta, 1.5); // Hertz, no damping at e = 1
  EXPECT_NEAR(f.fx / f_n, 1.0, 1e-12);
  g.vty = 1e3; // a slide far past the cap: |F_t| = mu F_n
  Law::evaluate(g, p, xi, f);
  EXPECT_NEAR(std::fabs(f.fy) / (0.5 * f_n), 1.0, 1e-12);
}

// tests/scenes/hertz_mindlin_pile.toml: 216 grains poured into an 8 mm box
// with Hertz, Tsuji, Mindlin and a constant rolling torque, for 0.05 s.
TEST(HertzMindlin, APileRunsInASceneAndEndsAlikeOnOneAndTwoThreads) {
  const SceneSpec spec =
      load_scene(std::string(HEAPFLOW_SOURCE_DIR) + "/tests/scenes/hertz_mindlin_pile.toml");
  std::string hash[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    BuiltScene b = build(spec);
    b.sim->step(b.derived.steps);
    hash[threads - 1] = b.sim->state_sha256();
    const ParticleStore& s = b.sim->particles();
    ASSERT_EQ(s.size(), 216u);
    for (std::size_t i = 0; i < s.size(); ++i) {
      ASSERT_TRUE(std::isfinite(s.x[i] + s.y[i] + s.z[i])) << i;
      EXPECT_GT(s.z[i], 0.0) << i; // above the floor, inside the side walls
      EXPECT_GT(s.x[i], 0.0) << i;
      EXPECT_LT(s.x[i], 0.008) << i;
      EXPECT_LT(std::hypot(s.vx[i], s.vy[i], s.vz[i]), 0.5) << i; // fell 6 mm: 0.34 m/s
    }
  }
  omp_set_num_threads(1);
  EXPECT_EQ(hash[0], hash[1]);
}

TEST(HertzMindlin, ALawTheModelsDoNotCombineIsRefusedNamingTheKey) {
  const auto message = [](const std::string& contact) {
    try {
      load_scene_text(fmt::format("[time]\nsteps = 10\n{}[contact]\n{}[[particles]]\n"
                                  "position = [0.0, 0.0, 0.0]\nradius = 0.001\nmaterial = \"g\"\n",
                                  materials(), contact),
                      "x.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("normal = \"hertz\"\nrestitution = 0.5\ntangential = \"linear_history\"\n"
                    "mu = 0.5\n")
                .find("contact.tangential: \"linear_history\" works with normal = \"hooke\", "
                      "not \"hertz\""),
            std::string::npos);
  EXPECT_NE(message("normal = \"hertz\"\nclip_normal = true\nrestitution = 0.5\n")
                .find("contact.clip_normal: normal = \"hertz\" has no clipped form"),
            std::string::npos);
  EXPECT_NE(message("normal = \"hooke\"\nk_n = 1e3\nrestitution = 0.5\ntangential = "
                    "\"mindlin\"\nmu = 0.5\n")
                .find("works with normal = \"hertz\", not \"hooke\""),
            std::string::npos);
}

TEST(HertzMindlin, AMaterialWithoutItsModulusIsRefusedNamingTheKey) {
  try {
    load_scene_text("[time]\nsteps = 10\n[[materials]]\nname = \"g\"\ndensity = 2500.0\n"
                    "[contact]\nnormal = \"hertz\"\nrestitution = 0.5\n[[particles]]\n"
                    "position = [0.0, 0.0, 0.0]\nradius = 0.001\nmaterial = \"g\"\n",
                    "x.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "materials[0].youngs_modulus: missing (required by contact.normal = \"hertz\")"),
              std::string::npos)
        << e.what();
  }
}

} // namespace
} // namespace hf
