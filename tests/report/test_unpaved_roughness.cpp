// The wavelength selection's default roughness is an unpaved road's (docs/model.md §2.8):
// the IRI of ISO 8608 class centres, against the World Bank's scale (about 2 m/km for a good
// paved road, 6 moderately rough paved, 12 extremely rough paved, up to about 20 for an
// extremely rough unpaved road).
#include "catch.h"

#include "config/config.h"
#include "profile/iri.h"
#include "profile/iso8608.h"
#include "sim/road_profile.h"

namespace sim = washboard::sim;
namespace profile = washboard::profile;

namespace {

// The IRI of a 1 km loop of class `index`'s centre, from its fundamental to 10 cycles/m.
double class_iri(int index) {
  sim::Road road;
  road.initial = sim::RoadInitial::kRandom;
  road.length_m = 1000;
  road.roughness.gd_n0_m3 = profile::iso_class_centre_m3(index);
  road.roughness.seed = 1;
  road.n_max_cycles_per_m = 10;
  const int cells = 32768;
  const std::vector<double> h = sim::road_heights(sim::random_road_modes(road), cells);
  const profile::IriResult iri =
      profile::international_roughness_index(h, road.length_m / cells, true);
  REQUIRE(iri.iri_m_per_km);
  return *iri.iri_m_per_km;
}

}  // namespace

TEST_CASE("roughness: the default class has an unpaved road's IRI and class B a paved road's",
          "[report]") {
  // Measured: B 4.30, C 8.61, D 17.2 m/km (seeds 2 and 3 within 3 %).
  const double b = class_iri(1), d = class_iri(3);
  CHECK(b > 4.0);
  CHECK(b < 4.6);  // below a moderately rough paved road's 6
  CHECK(d > 16.0);
  CHECK(d < 18.5);  // above the roughest paved road's 12, below the roughest unpaved 20
  // Each class doubles the rms, so the IRI.
  CHECK(d / b == Approx(4).epsilon(0.05));
  CHECK(washboard::app::Config{}.wavelength_selection.iso_class == "D");
}
