#pragma once
// A small SVG builder for certnav's figures: world coordinates (metres, y up) inside a flipped group,
// captions and legends in screen coordinates. Stroke widths are given in screen pixels.

#include "certnav/lib/map_obstacles.hpp"
#include "certnav/lib/types.hpp"

#include <array>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace certnav {

class SvgWriter {
 public:
  SvgWriter(const Box& view, double width_px);

  void title(const std::string& title, const std::string& subtitle);
  void begin_world();
  void end_world();
  /// \brief The window's cells as an embedded PNG (one pixel per cell).
  void raster(const MapObstacles& map);
  void polygons(const std::vector<Polygon>& polygons, const std::string& fill, double opacity,
                const std::string& stroke);
  void circle(const Disc& disc, const std::string& fill, double opacity, const std::string& stroke);
  void star(const Vec2& centre, double radius, const std::string& fill);
  /// \brief A polyline `width_px` screen pixels wide (dashed: a planned path).
  void polyline(const std::vector<Vec2>& points, const std::string& stroke, double width_px, double opacity,
                bool dashed = false);
  /// \brief A polyline `width_m` metres wide with round ends: the area a disc sweeps along it.
  void tube(const std::vector<Vec2>& points, const std::string& stroke, double width_m, double opacity);
  /// \brief Ids inside the SVG get this prefix (several figures inlined in one HTML page).
  void set_id_prefix(const std::string& prefix) { id_prefix_ = prefix; }
  /// \brief Legend entries (swatch colour, text) below the world; the colour kRobotColours draws a
  /// swatch of the robot palette (for what is drawn in each robot's colour).
  void legend(const std::vector<std::pair<std::string, std::string>>& entries);
  static constexpr const char* kRobotColours = "robots";
  /// \brief A text label centred on a world point, with a white halo (call after end_world()).
  void label(const Vec2& at, const std::string& text, const std::string& colour, double size_px = 11.0);
  /// \brief A label of a point (a robot's start or goal) for labels(): its text and colour, and the disc
  /// of the thing it names (world coordinates), which it may cover.
  struct PointLabel {
    Disc own;
    std::string text;
    std::string colour;
  };
  /// \brief The labels placed one after the other, each on its point if there it overlaps no label
  /// placed before and no `avoid` disc but those at its spot, else at the first free place on rings around the
  /// point (8 directions, rings a label's height apart), with a thin leader line to the point; a label
  /// with no free place within the rings goes on its point. Returns the boxes (screen px: x, y of the
  /// top left corner, width, height) where they went. (Call after end_world().)
  std::vector<std::array<double, 4>> labels(const std::vector<PointLabel>& labels, const std::vector<Disc>& avoid,
                                            double size_px = 11.0);
  /// \brief Metre ticks and numbers along the view's bottom and left edges and a scale bar (call after end_world()).
  void metre_axes();
  std::string finish();

  static std::string palette(std::size_t i);
  static std::string escape(const std::string& text);
  /// \brief RFC 4648 base64 (embedded PNGs here, data-URI figures in the HTML report).
  static std::string base64(std::string_view data);

 private:
  /// \brief A length of `px` screen pixels in world units (strokes inside the world group).
  [[nodiscard]] double world_px(double px) const { return px / scale_; }
  /// \brief x' = (x − min x)·s, y' = top + (max y − y)·s.
  [[nodiscard]] Vec2 to_screen(const Vec2& p) const {
    return {(p.x() - view_.min.x()) * scale_, top_margin_px_ + (view_.max.y() - p.y()) * scale_};
  }

  Box view_;
  double width_px_;
  double height_px_;
  double scale_;
  double top_margin_px_ = 48.0;
  std::ostringstream body_;
  std::string id_prefix_;
};

}  // namespace certnav
