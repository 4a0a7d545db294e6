// A figure of the report drawn lazily: the builder and its data kept until the page asks.
#pragma once

#include <functional>
#include <utility>

#include "render/figures.h"
#include "report/figure_data.h"

namespace washboard::report::detail {

// A figure drawn from `data` by `builder` at `size` when the page asks for it.
template <class Data, class Builder>
std::function<Drawing()> drawn_by(Builder builder, Data data, render::FigureSize size) {
  return [builder, data = std::move(data), size] {
    render::Figure figure = builder(data, size);
    Drawing out;
    out.image = figure.render();
    out.boxes = figure.boxes();
    return out;
  };
}

}  // namespace washboard::report::detail
