// Validation of the hulls' hydrostatics (docs/model.md §18.2) against the BEM files of
// /work/shared/data/hulls (tests/data/hull_profiles/README.md gives the provenance): the volume,
// waterplane (C33 / rho g) and centre of buoyancy of the profile at the still-water level against
// the values WAMIT prints for its mesh, within 0.5 % (the mesh's discretisation). Figures printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "wavebuoy/config/config.hpp"
#include "wavebuoy/io/files.hpp"
#include "wavebuoy/model/hull.hpp"

namespace wavebuoy {
namespace {

const std::string kDir = std::string(WAVEBUOY_TEST_DATA_DIR) + "/hull_profiles/";

hull::Hull load(const std::string& name) {
  const std::string path = kDir + name;
  return hull::Hull::profile(parse_profile_csv(read_text_input(path), path));
}

struct Printed {
  const char* file;
  double volume, waterplane, zb;  // NaN: not printed
  double origin = 0.0;            // the file's body origin (z above still water) of its zB
};

void check(const char* what, const hull::Hull& h, const Printed& ref) {
  const double v = h.submerged_volume(0.0), a = h.waterplane_area(0.0);
  const double zb = h.buoyancy_centre(0.0) - ref.origin;
  std::printf("%-16s V %.6g m^3 (%s: %.6g, %+.3f %%)  Awp %.6g m^2 (%.6g, %+.3f %%)", what, v,
              ref.file, ref.volume, 100.0 * (v / ref.volume - 1.0), a, ref.waterplane,
              100.0 * (a / ref.waterplane - 1.0));
  if (std::isfinite(ref.zb)) {
    std::printf("  zB %.5g m (%.5g, %+.3f %%)", zb, ref.zb, 100.0 * (zb / ref.zb - 1.0));
  }
  std::printf("\n");
  EXPECT_NEAR(v / ref.volume, 1.0, 0.005) << what;
  EXPECT_NEAR(a / ref.waterplane, 1.0, 0.005) << what;
  if (std::isfinite(ref.zb)) {
    EXPECT_NEAR(zb / ref.zb, 1.0, 0.005) << what;
  }
}

TEST(HullHydrostatics, WecSimCylinder) {
  const hull::Hull h = load("wecsim_cylinder.csv");
  check("WEC-Sim cylinder", h, {"cyl.out", 0.241761, 0.38375, NAN});
  // Capytaine's hydrostatic stiffness K33 = 3764.56 N/m (capytaine_KH.dat; rho 1000, g 9.81).
  const double c33 = h.heave_stiffness(1000.0, 9.81, 0.0);
  std::printf("  C33 %.6g N/m (capytaine_KH.dat 3764.56, %+.3f %%)\n", c33,
              100.0 * (c33 / 3764.56 - 1.0));
  EXPECT_NEAR(c33 / 3764.56, 1.0, 0.005);
  // The exact cylinder (README: 0.24245 m^3, 0.38485 m^2).
  EXPECT_NEAR(h.submerged_volume(0.0), 0.24245, 5e-6);
  EXPECT_NEAR(h.waterplane_area(0.0), 0.38485, 5e-6);
}

TEST(HullHydrostatics, WaveBot) {
  check("WaveBot", load("wavebot.csv"), {"waveBotBuoy.out", 0.858417, 2.4422, -0.197156});
}

TEST(HullHydrostatics, Rm3Float) {
  const hull::Hull h = load("rm3_float.csv");
  // rm3.out gives body 1's zB about its body origin, the centre of gravity at z = -0.72 m.
  check("RM3 float", h, {"rm3.out", 725.833, 285.52, -0.572734, -0.72});
  // README: mass 725 834 kg = rho V at the draft of 3 m (buoy.mass = "equilibrium").
  EXPECT_NEAR(h.equilibrium_mass(1000.0, 3.0) / 725834.0, 1.0, 0.005);
  EXPECT_NEAR(-h.equilibrium_height(1000.0, 9.81, h.equilibrium_mass(1000.0, 3.0), 0.0), 0.0, 1e-9);
}

}  // namespace
}  // namespace wavebuoy
