// Fixed, made-up data for every figure type: the golden-checksum tests and the render
// benchmark use the same pictures. Not physics, only plausible shapes; test fixtures, not
// part of the program (library washboard_render_samples, tests/render_samples/).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "render/figures.h"

namespace washboard::render {

struct SampleFigure {
  std::string name;  // file stem, e.g. "consolidation"
  Figure figure;
};

std::vector<SampleFigure> sample_figures(const FigureSize& size = {});
std::vector<std::string> sample_names();  // the above plus "spring_mass_sketch"
// Renders one sample (any of sample_names()) to an image.
Image render_sample(const std::string& name, const FigureSize& size = {});

}  // namespace washboard::render
