// sim/traffic_clock: the model's loading time as tyre passes and calendar days, and the time
// G first reaches a trigger.
#include "catch.h"

#include <vector>

#include "sim/traffic_clock.h"

using namespace washboard::sim;

TEST_CASE("traffic clock: the paper's own example, 0.2 s of loading an hour", "[sim]") {
  // §5: a 20 cm patch at 10 m/s is 0.02 s; ten vehicles an hour give 0.2 s an hour, "about
  // 30 minutes a year" (the paper counts one patch a vehicle).
  Traffic paper;
  paper.vehicles_per_day = 240;
  paper.axles_per_vehicle = 1;
  paper.patch_length_m = 0.20;
  Vehicle car;
  car.speed_m_s = 10;
  CHECK(loading_s_per_day(paper, car) / 24 == Approx(0.2).epsilon(1e-12));
  const double minutes_a_year = 365.25 * loading_s_per_day(paper, car) / 60;
  CHECK(minutes_a_year > 29);
  CHECK(minutes_a_year < 30);
  const CalendarTime hour = calendar_time(0.2, paper, car);
  CHECK(hour.days == Approx(1.0 / 24).epsilon(1e-12));
  CHECK(hour.passes == Approx(10).epsilon(1e-12));  // ten vehicles, one patch each
}

TEST_CASE("traffic clock: the default patch is the contact area's square tyre patch", "[sim]") {
  const Traffic defaults;
  Vehicle car;  // 0.16 m²: four 20 cm x 20 cm patches
  CHECK(patch_length_m(defaults, car) == Approx(0.20).epsilon(1e-12));
  Traffic lorry;
  lorry.axles_per_vehicle = 4;  // eight patches share the area
  car.contact_area_m2 = 0.32;
  CHECK(patch_length_m(lorry, car) == Approx(0.20).epsilon(1e-12));
  lorry.patch_length_m = 0.3;  // given: taken as it is
  CHECK(patch_length_m(lorry, car) == 0.3);
}

TEST_CASE("traffic clock: an hour of loading at the defaults", "[sim]") {
  const Traffic defaults;  // 240 vehicles a day, 2 axles, 20 cm
  const Vehicle car;       // 10 m/s
  CHECK(loading_s_per_day(defaults, car) == Approx(9.6).epsilon(1e-12));  // 480 x 0.02 s
  const CalendarTime k = calendar_time(3600, defaults, car);
  CHECK(k.days == Approx(375).epsilon(1e-12));
  CHECK(k.passes == Approx(180000).epsilon(1e-12));
  // Passes counted two ways agree: t v / l, and days x vehicles x axles.
  CHECK(k.passes == Approx(k.days * 240 * 2).epsilon(1e-12));
}

TEST_CASE("traffic clock: mixed traffic shares the loading time", "[sim]") {
  Traffic t;
  t.vehicles_per_day = 300;
  VehicleClass car, van;
  car.vehicle.speed_m_s = 10, car.share = 0.25;
  van.vehicle.speed_m_s = 8, van.vehicle.contact_area_m2 = 0.22, van.share = 0.75;
  const std::vector<VehicleClass> mix = {car, van};
  const double day = loading_s_per_day(t, mix);
  // Each class's vehicles give its share of the day's loading; they add up to the volume.
  double vehicles = 0;
  for (const VehicleClass& c : mix) {
    const double per_vehicle =
        t.axles_per_vehicle * patch_length_m(t, c.vehicle) / c.vehicle.speed_m_s;
    vehicles += c.share * day / per_vehicle;
  }
  CHECK(vehicles == Approx(300).epsilon(1e-12));
  // One class of share 1 is the one-vehicle clock.
  VehicleClass alone = car;
  alone.share = 1;
  CHECK(loading_s_per_day(t, std::vector<VehicleClass>{alone}) ==
        Approx(loading_s_per_day(t, car.vehicle)).epsilon(1e-15));
  const CalendarTime k = calendar_time(600, t, mix);
  CHECK(k.passes == Approx(k.days * 300 * 2).epsilon(1e-12));
}

TEST_CASE("traffic clock: the time to a trigger, linear between outputs", "[sim]") {
  const std::vector<double> t = {0, 100, 200, 300}, g = {1e-3, 2e-3, 3e-3, 4e-3};
  const TriggerTime half = time_to_amplitude(t, g, 2.5e-3);
  CHECK(half.reached);
  CHECK(half.loading_s == Approx(150).epsilon(1e-12));
  CHECK(half.final_amplitude_m == 4e-3);
  // G(270 s) = 3.7 mm: 7.5 % over the last tenth, far from saturated.
  CHECK(half.last_tenth_change == Approx(0.075).epsilon(1e-12));
  CHECK_FALSE(half.saturated);

  const TriggerTime never = time_to_amplitude(t, g, 5e-3);
  CHECK_FALSE(never.reached);
  CHECK(never.loading_s == -1);

  const TriggerTime at_start = time_to_amplitude(t, g, 1e-3);
  CHECK(at_start.reached);
  CHECK(at_start.loading_s == 0);

  // Slowing but not stopped: the last tenth holds 5 % of the whole change, not saturated.
  const std::vector<double> slowing = {2e-3, 2.1e-3, 2.19e-3, 2.2e-3};
  const TriggerTime slow = time_to_amplitude(t, slowing, 4e-3);
  CHECK_FALSE(slow.reached);
  CHECK_FALSE(slow.saturated);
  // Stopped: the last tenth holds under 1 % of it.
  const std::vector<double> stopped = {2e-3, 2.1e-3, 2.199e-3, 2.2e-3};
  const TriggerTime still = time_to_amplitude(t, stopped, 4e-3);
  CHECK(still.saturated);
  CHECK(still.last_tenth_change > 0);
  CHECK(still.last_tenth_change < 2e-4);
  // Nothing moves at all (a flat run): saturated, not a division by zero.
  const std::vector<double> flat(4, 2e-3);
  CHECK(time_to_amplitude(t, flat, 4e-3).saturated);
  // Falling steadily: not saturated.
  const std::vector<double> falling = {4e-3, 3e-3, 2e-3, 1e-3};
  CHECK_FALSE(time_to_amplitude(t, falling, 5e-3).saturated);
}

TEST_CASE("traffic clock: the grading triggers", "[sim]") {
  const auto triggers = grading_triggers(0.025, 0.02);
  REQUIRE(triggers.size() == 2);
  CHECK(triggers[0] == std::pair<std::string, double>{"depth", 0.025});
  CHECK(triggers[1] == std::pair<std::string, double>{"doubling", 0.04});
}

TEST_CASE("traffic clock: per-class volumes give the shares and each class's loading", "[sim]") {
  Traffic t;  // 2 axles; patches from each class's contact area
  VehicleClass car, van;
  car.vehicle.speed_m_s = 10;                                     // 0.16 m²: 20 cm patches
  van.vehicle.speed_m_s = 8, van.vehicle.contact_area_m2 = 0.36;  // 30 cm patches
  std::vector<VehicleClass> mix = {car, van};
  const std::vector<double> volumes = {150, 50};
  const std::vector<double> shares = shares_from_volumes(t, mix, volumes);
  REQUIRE(shares.size() == 2);
  // By hand: a car loads a point 2 x 0.2 / 10 = 0.04 s, a van 2 x 0.3 / 8 = 0.075 s; 150 cars
  // 6 s a day, 50 vans 3.75 s: shares 6 / 9.75 and 3.75 / 9.75.
  CHECK(shares[0] == Approx(6 / 9.75).epsilon(1e-12));
  CHECK(shares[1] == Approx(3.75 / 9.75).epsilon(1e-12));
  CHECK(shares[0] + shares[1] == Approx(1).epsilon(1e-14));
  mix[0].share = shares[0], mix[1].share = shares[1];
  t.vehicles_per_day = 200;  // their sum, as the configuration sets it
  // The clock's L_day is then the classes' own loading, 9.75 s a day, not 200 cars' 8 s.
  CHECK(loading_s_per_day(t, mix) == Approx(9.75).epsilon(1e-12));
  // And the volumes the shares imply are the ones given (the inverse).
  const std::vector<double> back = class_volumes(t, mix);
  REQUIRE(back.size() == 2);
  CHECK(back[0] == Approx(150).epsilon(1e-12));
  CHECK(back[1] == Approx(50).epsilon(1e-12));
  // A day of traffic is a day: each class's tyres pass N_i a times.
  const CalendarTime day = calendar_time(9.75, t, mix);
  CHECK(day.days == Approx(1).epsilon(1e-12));
  CHECK(day.passes == Approx(200 * 2).epsilon(1e-12));
}

TEST_CASE("traffic clock: a case's calendar is the typed reading the summary line uses", "[sim]") {
  const Traffic t;
  VehicleClass car;
  const std::vector<double> t_s = {0, 600, 1200, 1800}, g_m = {0.020, 0.024, 0.026, 0.027};
  const CaseCalendar k = case_calendar(t, {car}, t_s, g_m, grading_triggers(0.025, g_m.front()));
  REQUIRE(k.outputs.size() == t_s.size());
  CHECK(k.loading_s_per_day == Approx(9.6).epsilon(1e-12));
  CHECK(k.outputs.back().days == Approx(1800 / 9.6).epsilon(1e-12));
  REQUIRE(k.class_volumes.size() == 1);
  CHECK(k.class_volumes[0] == Approx(240).epsilon(1e-12));
  REQUIRE(k.triggers.size() == 2);
  CHECK(k.triggers[0].name == "depth");
  REQUIRE(k.triggers[0].time.reached);
  // 25 mm halfway between 24 mm (600 s) and 26 mm (1200 s): 900 s, 93.75 days, 45000 passes.
  CHECK(k.triggers[0].at.loading_s == Approx(900).epsilon(1e-12));
  CHECK(k.triggers[0].at.days == Approx(93.75).epsilon(1e-12));
  CHECK(k.triggers[0].at.passes == Approx(45000).epsilon(1e-12));
  CHECK(k.triggers[1].name == "doubling");
  CHECK_FALSE(k.triggers[1].time.reached);
  CHECK(k.triggers[1].time.final_amplitude_m == 0.027);
}
