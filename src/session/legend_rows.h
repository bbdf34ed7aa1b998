#pragma once
// Shared by the two picture writers (roadmap_render.cc, world_render.cc): the numbers they print
// and how a legend's entries flow into rows under the map.

#include <cstdio>
#include <string>
#include <vector>

#include "dep/io/image.h"

namespace dep::render_detail {

// `v` with `decimals` digits after the point.
inline std::string formatNumber(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

// Width of a legend entry's swatch at font scale s [px].
inline int swatchWidth(int s) { return 14 * s; }

// Places `entries` (each with `text`, `x`, `y`) left to right from height `y`, starting a new row
// where an entry would pass the picture's right padding; returns the height below the last row
// and the padding.
template <class Entry>
int flowLegend(std::vector<Entry>& entries, int image_w, int pad, int s, int y) {
  const int row_h = 11 * s;
  int x = pad;
  bool row_used = false;
  for (Entry& e : entries) {
    const int w = swatchWidth(s) + 4 * s + Image::textSize(e.text, s).x() + 12 * s;
    if (row_used && x + w > image_w - pad) {
      x = pad;
      y += row_h;
    }
    e.x = x;
    e.y = y;
    x += w;
    row_used = true;
  }
  if (row_used) y += row_h;
  return y + pad;
}

}  // namespace dep::render_detail
