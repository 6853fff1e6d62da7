#include "svg_writer.hpp"

#include <stb/stb_image_write.h>

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>

namespace certnav {
namespace {

void append_png(void* context, void* data, int size) {
  auto* out = static_cast<std::vector<unsigned char>*>(context);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out->insert(out->end(), bytes, bytes + size);
}

}  // namespace

std::string SvgWriter::base64(std::string_view data) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(data[i])); };
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const unsigned n =
        (byte(i) << 16U) | (i + 1 < data.size() ? byte(i + 1) << 8U : 0U) | (i + 2 < data.size() ? byte(i + 2) : 0U);
    out += kAlphabet[(n >> 18U) & 63U];
    out += kAlphabet[(n >> 12U) & 63U];
    out += i + 1 < data.size() ? kAlphabet[(n >> 6U) & 63U] : '=';
    out += i + 2 < data.size() ? kAlphabet[n & 63U] : '=';
  }
  return out;
}

SvgWriter::SvgWriter(const Box& view, double width_px) : view_(view), width_px_(width_px) {
  scale_ = width_px / view.size().x();
  height_px_ = view.size().y() * scale_;
}

std::string SvgWriter::escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string SvgWriter::palette(std::size_t i) {
  static const std::array<const char*, 10> colours{"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b",
                                                   "#e377c2", "#17becf", "#bcbd22", "#ff7f0e", "#7f7f7f"};
  return colours[i % colours.size()];
}

void SvgWriter::title(const std::string& title, const std::string& subtitle) {
  body_ << fmt::format(
               R"svg(<text x="8" y="20" font-family="sans-serif" font-size="16" font-weight="bold">{}</text>)svg",
               escape(title))
        << '\n'
        << fmt::format(R"svg(<text x="8" y="40" font-family="sans-serif" font-size="12">{}</text>)svg",
                       escape(subtitle))
        << '\n';
}

void SvgWriter::begin_world() {
  // World (x right, y up) to screen: x' = (x − minx)·s, y' = top + (maxy − y)·s.
  // Clipped to the view: discs centred in the obstacle frame may reach beyond the workspace.
  body_
      << fmt::format(
             R"svg(<clipPath id="{}view"><rect x="0" y="{:.3f}" width="{:.3f}" height="{:.3f}"/></clipPath>)svg",
             id_prefix_, top_margin_px_, width_px_, height_px_)
      << fmt::format(
             R"svg(<g clip-path="url(#{}view)"><g transform="translate(0 {:.3f}) scale({:.6f} {:.6f}) translate({:.6f} {:.6f})">)svg",
             id_prefix_, top_margin_px_, scale_, -scale_, -view_.min.x(), -view_.max.y())
      << '\n';
}

void SvgWriter::end_world() { body_ << "</g></g>\n"; }

void SvgWriter::raster(const MapObstacles& map) {
  const RasterMask& m = map.mask;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) * 3U);
  for (int j = 0; j < m.height; ++j) {
    for (int i = 0; i < m.width; ++i) {
      const std::size_t src =
          static_cast<std::size_t>(j) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(i);
      // PNG rows run top to bottom; our rows bottom to top.
      const std::size_t dst = (static_cast<std::size_t>(m.height - 1 - j) * static_cast<std::size_t>(m.width) +
                               static_cast<std::size_t>(i)) *
                              3U;
      std::array<unsigned char, 3> c{255, 255, 255};
      switch (map.window_states[src]) {
        case CellState::kOccupied:
          c = {0, 0, 0};
          break;
        case CellState::kUnknown:
          c = {205, 205, 205};
          break;
        case CellState::kFree:
          if (m.obstacle[src] != 0) c = {224, 102, 102};
          break;
      }
      std::copy(c.begin(), c.end(), rgb.begin() + static_cast<std::ptrdiff_t>(dst));
    }
  }
  std::vector<unsigned char> png;
  stbi_write_png_to_func(append_png, &png, m.width, m.height, 3, rgb.data(), m.width * 3);
  const Box b = m.bounds();
  // The image is drawn upright in its own un-flipped frame.
  body_ << fmt::format(
               R"svg(<image x="{:.6f}" y="{:.6f}" width="{:.6f}" height="{:.6f}" transform="scale(1 -1)" )svg"
               R"svg(image-rendering="pixelated" preserveAspectRatio="none" href="data:image/png;base64,{}"/>)svg",
               b.min.x(), -b.max.y(), b.size().x(), b.size().y(),
               base64({reinterpret_cast<const char*>(png.data()), png.size()}))
        << '\n';
}

void SvgWriter::polygons(const std::vector<Polygon>& polygons, const std::string& fill, double opacity,
                         const std::string& stroke) {
  body_ << fmt::format(
      R"svg(<path fill="{}" fill-opacity="{}" fill-rule="evenodd" stroke="{}" stroke-width="{:.4g}" d=")svg", fill,
      opacity, stroke, world_px(1.0));
  const auto ring = [&](const Ring& r) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      body_ << (k == 0 ? "M" : "L") << fmt::format("{:.6g} {:.6g}", r[k].x(), r[k].y());
    }
    body_ << 'Z';
  };
  for (const Polygon& p : polygons) {
    ring(p.outer);
    for (const Ring& h : p.holes) ring(h);
  }
  body_ << "\"/>\n";
}

void SvgWriter::circle(const Disc& disc, const std::string& fill, double opacity, const std::string& stroke) {
  body_
      << fmt::format(
             R"svg(<circle cx="{:.6g}" cy="{:.6g}" r="{:.6g}" fill="{}" fill-opacity="{}" stroke="{}" stroke-width="{:.4g}"/>)svg",
             disc.center.x(), disc.center.y(), disc.radius_m, fill, opacity, stroke, world_px(0.6))
      << '\n';
}

void SvgWriter::star(const Vec2& centre, double radius, const std::string& fill) {
  body_ << fmt::format(R"svg(<path fill="{}" stroke="#000" stroke-width="{:.4g}" d=")svg", fill, world_px(0.6));
  for (int k = 0; k < 10; ++k) {
    const double angle = M_PI / 2.0 + k * M_PI / 5.0;
    const double r = (k % 2 == 0) ? radius : 0.45 * radius;
    body_ << (k == 0 ? "M" : "L")
          << fmt::format("{:.6g} {:.6g}", centre.x() + r * std::cos(angle), centre.y() + r * std::sin(angle));
  }
  body_ << "Z\"/>\n";
}

namespace {
void path_data(std::ostringstream& out, const std::vector<Vec2>& points) {
  for (std::size_t k = 0; k < points.size(); ++k)
    out << (k == 0 ? "M" : "L") << fmt::format("{:.6g} {:.6g}", points[k].x(), points[k].y());
}
}  // namespace

void SvgWriter::polyline(const std::vector<Vec2>& points, const std::string& stroke, double width_px, double opacity,
                         bool dashed) {
  if (points.size() < 2) return;
  body_ << fmt::format(
      R"svg(<path fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{:.4g}" stroke-linejoin="round"{} d=")svg",
      stroke, opacity, world_px(width_px),
      dashed ? fmt::format(R"svg( stroke-dasharray="{:.4g} {:.4g}")svg", world_px(6.0), world_px(4.0)) : std::string());
  path_data(body_, points);
  body_ << "\"/>\n";
}

void SvgWriter::tube(const std::vector<Vec2>& points, const std::string& stroke, double width_m, double opacity) {
  if (points.empty()) return;
  body_ << fmt::format(
      R"svg(<path fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{:.6g}" stroke-linecap="round" stroke-linejoin="round" d=")svg",
      stroke, opacity, width_m);
  path_data(body_, points.size() == 1 ? std::vector<Vec2>{points[0], points[0]} : points);
  body_ << "\"/>\n";
}

void SvgWriter::legend(const std::vector<std::pair<std::string, std::string>>& entries) {
  double x = 8.0;
  const double y = top_margin_px_ + height_px_ + 18.0;
  for (const auto& [colour, text] : entries) {
    if (colour == kRobotColours) {
      for (int k = 0; k < 3; ++k) {
        body_ << fmt::format(R"svg(<rect x="{:.1f}" y="{:.1f}" width="4" height="12" fill="{}"/>)svg", x + 4.0 * k,
                             y - 10.0, palette(static_cast<std::size_t>(k)));
      }
    } else {
      body_ << fmt::format(R"svg(<rect x="{:.1f}" y="{:.1f}" width="12" height="12" fill="{}"/>)svg", x, y - 10.0,
                           colour);
    }
    body_ << fmt::format(R"svg(<text x="{:.1f}" y="{:.1f}" font-family="sans-serif" font-size="12">{}</text>)svg",
                         x + 16.0, y, escape(text))
          << '\n';
    x += 28.0 + 7.0 * static_cast<double>(text.size());
  }
}

void SvgWriter::label(const Vec2& at, const std::string& text, const std::string& colour, double size_px) {
  const Vec2 p = to_screen(at);
  body_
      << fmt::format(
             R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" dominant-baseline="central" font-family="sans-serif" )svg"
             R"svg(font-size="{:.0f}" font-weight="bold" fill="{}" stroke="#ffffff" stroke-width="3" paint-order="stroke">{}</text>)svg",
             p.x(), p.y(), size_px, colour, escape(text))
      << '\n';
}

namespace {

using ScreenBox = std::array<double, 4>;  // x, y (top left), width, height

bool overlap(const ScreenBox& a, const ScreenBox& b) {
  return a[0] < b[0] + b[2] && b[0] < a[0] + a[2] && a[1] < b[1] + b[3] && b[1] < a[1] + a[3];
}

// Whether a box and a disc (screen px: centre, radius) overlap.
bool overlap(const ScreenBox& box, const Vec2& centre, double radius) {
  const double dx = std::max({box[0] - centre.x(), 0.0, centre.x() - (box[0] + box[2])});
  const double dy = std::max({box[1] - centre.y(), 0.0, centre.y() - (box[1] + box[3])});
  return dx * dx + dy * dy < radius * radius;
}

}  // namespace

std::vector<std::array<double, 4>> SvgWriter::labels(const std::vector<PointLabel>& labels,
                                                     const std::vector<Disc>& avoid, double size_px) {
  std::vector<ScreenBox> placed;
  for (const PointLabel& l : labels) {
    const Vec2 p = to_screen(l.own.center);
    const double own_px = l.own.radius_m * scale_;
    // (sans-serif bold digits and letters are about 0.62 of the font size wide; 2 px of halo around)
    const double w = 0.62 * size_px * static_cast<double>(l.text.size()) + 4.0, h = size_px + 4.0;
    const auto box_at = [&](const Vec2& c) { return ScreenBox{c.x() - w / 2.0, c.y() - h / 2.0, w, h}; };
    const auto free = [&](const ScreenBox& b) {
      for (const ScreenBox& other : placed) {
        if (overlap(b, other)) return false;
      }
      for (const Disc& d : avoid) {
        // (a disc at the label's own spot is its own: the robot arrived at the goal it names)
        const bool own = (d.center - l.own.center).norm() < std::max(0.5 * l.own.radius_m, 1e-9);
        if (!own && overlap(b, to_screen(d.center), d.radius_m * scale_)) return false;
      }
      return true;
    };
    Vec2 centre = p;
    bool moved = false;
    if (!free(box_at(p))) {
      // Up, right, down, left, then the diagonals; a ring's distance clears the point's own disc.
      static const std::array<Vec2, 8> kDirections{Vec2(0, -1), Vec2(1, 0), Vec2(0, 1),  Vec2(-1, 0),
                                                   Vec2(1, -1), Vec2(1, 1), Vec2(-1, 1), Vec2(-1, -1)};
      for (int ring = 0; ring < 6 && !moved; ++ring) {
        for (const Vec2& d : kDirections) {
          const double reach = own_px + 2.0 + ring * h;
          const Vec2 c = p + Vec2(d.x() * (reach + w / 2.0), d.y() * (reach + h / 2.0));
          if (free(box_at(c))) {
            centre = c;
            moved = true;
            break;
          }
        }
      }
    }
    const ScreenBox box = box_at(centre);
    if (moved) {
      // A leader line from the point's disc towards the label, when the label is not touching it.
      const Vec2 towards = centre - p;
      const double gap = towards.norm();
      if (gap > own_px + h) {
        const Vec2 from = p + towards * (own_px / gap);
        const Vec2 to = p + towards * ((gap - std::min(w, h) / 2.0) / gap);
        body_
            << fmt::format(
                   R"svg(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="0.8" stroke-opacity="0.8"/>)svg",
                   from.x(), from.y(), to.x(), to.y(), l.colour)
            << '\n';
      }
    }
    body_
        << fmt::format(
               R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="middle" dominant-baseline="central" font-family="sans-serif" )svg"
               R"svg(font-size="{:.0f}" font-weight="bold" fill="{}" stroke="#ffffff" stroke-width="3" paint-order="stroke">{}</text>)svg",
               centre.x(), centre.y(), size_px, l.colour, escape(l.text))
        << '\n';
    placed.push_back(box);
  }
  return placed;
}

namespace {

// A round tick spacing: 1, 2 or 5 times a power of ten, about `span` / `ticks`.
double nice_step(double span, double ticks) {
  const double raw = span / ticks, decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * decade >= raw) return m * decade;
  }
  return 10.0 * decade;
}

std::string metres(double v, double step) {
  return fmt::format("{:.{}f}", v, step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step))));
}

}  // namespace

void SvgWriter::metre_axes() {
  const double step = nice_step(std::max(view_.size().x(), view_.size().y()), 8.0);
  const double bottom = top_margin_px_ + height_px_;
  const auto tick_text = [&](double x, double y, const std::string& text, const char* anchor) {
    body_
        << fmt::format(
               R"svg(<text x="{:.1f}" y="{:.1f}" text-anchor="{}" font-family="sans-serif" font-size="10" fill="#333" )svg"
               R"svg(stroke="#ffffff" stroke-width="3" paint-order="stroke">{}</text>)svg",
               x, y, anchor, escape(text))
        << '\n';
  };
  for (double x = std::ceil(view_.min.x() / step) * step; x <= view_.max.x() + 1e-9; x += step) {
    const double sx = to_screen({x, view_.min.y()}).x();
    body_ << fmt::format(
        R"svg(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="#333" stroke-width="1"/>)svg", sx,
        bottom, bottom - 6.0);
    tick_text(sx, bottom - 9.0, metres(x, step), "middle");
  }
  for (double y = std::ceil(view_.min.y() / step) * step; y <= view_.max.y() + 1e-9; y += step) {
    const double sy = to_screen({view_.min.x(), y}).y();
    body_ << fmt::format(R"svg(<line x1="0" y1="{0:.1f}" x2="6" y2="{0:.1f}" stroke="#333" stroke-width="1"/>)svg", sy);
    tick_text(9.0, sy + 3.5, metres(y, step), "start");
  }
  // The scale bar, bottom right: `step` metres.
  const double bar = step * scale_, right = width_px_ - 12.0, y = bottom - 24.0;
  body_ << fmt::format(
      R"svg(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="5" fill="#000" stroke="#fff" stroke-width="1"/>)svg",
      right - bar, y, bar);
  // (one label at the bar, not a second one over the map's top corner: "x, y in metres" there overlapped it)
  tick_text(right, y - 4.0, metres(step, step) + " m; x, y in metres", "end");
}

std::string SvgWriter::finish() {
  const double total_height = top_margin_px_ + height_px_ + 30.0;
  return fmt::format(
      R"svg(<?xml version="1.0" encoding="UTF-8"?>)svg"
      "\n"
      R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}">)svg"
      "\n<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n{}</svg>\n",
      width_px_, total_height, width_px_, total_height, body_.str());
}

}  // namespace certnav
