#include "SceneView.hpp"

#include "io/FrameView.hpp"
#include "render/Figures.hpp"
#include "render/Snapshot.hpp"

namespace hf::ui {

render::SceneGeometry geometry_of(const steer::Session& s) {
  render::SceneGeometry g;
  const Vec3& grav = s.sim().gravity();
  g.gravity = {grav.x(), grav.y(), grav.z()};
  for (const Plane& p : s.sim().walls())
    g.walls.push_back({p.name,
                       {p.point.x(), p.point.y(), p.point.z()},
                       {p.normal.x(), p.normal.y(), p.normal.z()}});
  const SceneSpec& spec = s.scene();
  g.lo = {0, 0, 0};
  g.hi = {spec.channel->length, spec.channel->width, spec.hopper->region_max.z()};
  g.has_extent = true;
  return g;
}

SceneView::SceneView(int width, int height, int chart_width, int chart_height)
    : m_scene_canvas(width, height), m_chart_canvas(chart_width, chart_height) {}

const Image& SceneView::draw_scene(const steer::Session& s) {
  render::SnapshotStyle style;
  style.field = s.color_field();
  style.range = s.color_range();
  render::draw_snapshot(m_scene_canvas, geometry_of(s), frame_view(s.sim()), style);
  m_scene.rgb = m_scene_canvas.rgb_top_down();
  m_scene.width = m_scene_canvas.width();
  m_scene.height = m_scene_canvas.height();
  return m_scene;
}

const Image& SceneView::draw_growth(const steer::Session& s) {
  Series area;
  if (const Series* a = s.series(s.heap_area_name())) area = *a;
  render::growth_figure(m_chart_canvas, area, s.growth().fit, "");
  m_chart.rgb = m_chart_canvas.rgb_top_down();
  m_chart.width = m_chart_canvas.width();
  m_chart.height = m_chart_canvas.height();
  return m_chart;
}

} // namespace hf::ui
