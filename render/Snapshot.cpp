#include "Snapshot.hpp"

#include "ColorMap.hpp"

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPointData.h>
#include <vtkPointGaussianMapper.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace hf::render {
namespace {

// Sphere impostor: the splat is a screen-aligned square; discard outside the
// unit disc and darken towards the rim as a diffuse sphere lit from the eye
// would (brightness ~ cos of the angle to the normal = sqrt(1 - r^2)).
const char* kSphereSplat = "//VTK::Color::Impl\n"
                           "float dist2 = dot(offsetVCVSOutput.xy, offsetVCVSOutput.xy);\n"
                           "if (dist2 > 1.0) { discard; }\n"
                           "float shade = sqrt(1.0 - dist2);\n"
                           "ambientColor *= 0.35 + 0.65 * shade;\n"
                           "diffuseColor *= 0.35 + 0.65 * shade;\n";

// The rotation taking gravity to -z (the lab frame: the channel appears tilted).
vtkSmartPointer<vtkTransform> lab_transform(const SceneGeometry& g, bool lab) {
  auto t = vtkSmartPointer<vtkTransform>::New();
  const double gx = g.gravity[0], gy = g.gravity[1], gz = g.gravity[2];
  const double norm = std::sqrt(gx * gx + gy * gy + gz * gz);
  if (!lab || norm == 0) return t;
  // axis = g x (-z) = (-gy, gx, 0); angle = acos(g . (-z) / |g|)
  const double ax = -gy, ay = gx;
  const double s = std::sqrt(ax * ax + ay * ay);
  if (s < 1e-12 * norm) return t;
  const double angle = std::acos(std::clamp(-gz / norm, -1.0, 1.0)) * 180.0 / M_PI;
  t->RotateWXYZ(angle, ax / s, ay / s, 0.0);
  return t;
}

struct Box {
  double lo[3], hi[3];
};

Box scene_box(const SceneGeometry& g, const FrameView& f) {
  Box b{};
  if (g.has_extent) {
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = g.lo[static_cast<std::size_t>(k)];
      b.hi[k] = g.hi[static_cast<std::size_t>(k)];
    }
    return b;
  }
  for (int k = 0; k < 3; ++k) {
    b.lo[k] = std::numeric_limits<double>::infinity();
    b.hi[k] = -b.lo[k];
  }
  for (std::size_t i = 0; i < f.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = std::min(b.lo[k], f.position[3 * i + std::size_t(k)] - f.radius[i]);
      b.hi[k] = std::max(b.hi[k], f.position[3 * i + std::size_t(k)] + f.radius[i]);
    }
  if (f.size() == 0)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = 0;
      b.hi[k] = 1;
    }
  return b;
}

vtkSmartPointer<vtkActor> grain_actor(const FrameView& f, const std::vector<std::size_t>& pick,
                                      const std::vector<double>* values, vtkLookupTable* lut) {
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(pick.size()));
  vtkNew<vtkFloatArray> radius;
  radius->SetName("radius");
  radius->SetNumberOfValues(static_cast<vtkIdType>(pick.size()));
  vtkNew<vtkDoubleArray> value;
  value->SetName("value");
  value->SetNumberOfValues(values ? static_cast<vtkIdType>(pick.size()) : 0);
  for (std::size_t k = 0; k < pick.size(); ++k) {
    const std::size_t i = pick[k];
    const auto id = static_cast<vtkIdType>(k);
    pts->SetPoint(id, f.position[3 * i], f.position[3 * i + 1], f.position[3 * i + 2]);
    radius->SetValue(id, static_cast<float>(f.radius[i]));
    if (values) value->SetValue(id, (*values)[i]);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  poly->GetPointData()->AddArray(radius);
  if (values) poly->GetPointData()->AddArray(value);
  vtkNew<vtkPointGaussianMapper> mapper;
  mapper->SetInputData(poly);
  mapper->SetScaleArray("radius");
  mapper->SetScaleFactor(1.0);
  mapper->SetSplatShaderCode(kSphereSplat);
  mapper->SetTriangleScale(1.0); // the splat triangle then just circumscribes the unit disc
  mapper->EmissiveOff();
  if (values) {
    mapper->SetLookupTable(lut);
    mapper->SetScalarModeToUsePointFieldData();
    mapper->SelectColorArray("value");
    mapper->SetColorModeToMapScalars();
    mapper->UseLookupTableScalarRangeOn();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  if (!values) actor->GetProperty()->SetColor(0.55, 0.55, 0.55);
  return actor;
}

// A wall drawn as the face of the scene box it lies on, when its normal is
// along an axis; other walls are not drawn.
vtkSmartPointer<vtkActor> wall_actor(const WallPlane& w, const Box& b, bool filled) {
  int axis = -1;
  for (int k = 0; k < 3; ++k)
    if (std::abs(w.normal[std::size_t(k)]) > 1.0 - 1e-9) axis = k;
  if (axis < 0) return nullptr;
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  double o[3], p1[3], p2[3];
  for (int k = 0; k < 3; ++k)
    o[k] = p1[k] = p2[k] = b.lo[k];
  o[axis] = p1[axis] = p2[axis] = w.point[std::size_t(axis)];
  p1[u] = b.hi[u];
  p2[v] = b.hi[v];
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(o);
  plane->SetPoint1(p1);
  plane->SetPoint2(p2);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(plane->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  if (filled) {
    actor->GetProperty()->SetColor(0.93, 0.93, 0.95);
    actor->GetProperty()->LightingOff();
  } else {
    actor->GetProperty()->SetRepresentationToWireframe();
    actor->GetProperty()->SetColor(0.3, 0.3, 0.3);
    actor->GetProperty()->SetLineWidth(1.5);
    actor->GetProperty()->LightingOff();
  }
  return actor;
}

std::string field_label(const std::string& field) {
  if (field == "speed" || field == "vx" || field == "vy" || field == "vz") return field + " [m/s]";
  if (field == "radius") return "radius [m]";
  return field;
}

} // namespace

std::vector<std::size_t> visible_from_front(const FrameView& f) {
  const std::size_t n = f.size();
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i)
    all[i] = i;
  if (n == 0) return all;
  double r_min = f.radius[0], r_max = f.radius[0];
  double x0 = f.position[0], z0 = f.position[2];
  for (std::size_t i = 0; i < n; ++i) {
    r_min = std::min(r_min, f.radius[i]);
    r_max = std::max(r_max, f.radius[i]);
    x0 = std::min(x0, f.position[3 * i]);
    z0 = std::min(z0, f.position[3 * i + 2]);
  }
  if (!(r_min > 0)) return all;
  const double cell = r_min;
  auto key = [&](std::size_t i) {
    const auto cx = static_cast<std::int64_t>((f.position[3 * i] - x0) / cell);
    const auto cz = static_cast<std::int64_t>((f.position[3 * i + 2] - z0) / cell);
    return std::pair{cx, cz};
  };
  auto pack = [](std::int64_t cx, std::int64_t cz) { return (cx << 32) ^ (cz & 0xffffffff); };
  std::unordered_map<std::int64_t, double> front; // cell -> nearest y - r
  front.reserve(n / 2);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cz] = key(i);
    const double y = f.position[3 * i + 1] - f.radius[i];
    auto [it, fresh] = front.try_emplace(pack(cx, cz), y);
    if (!fresh) it->second = std::min(it->second, y);
  }
  std::vector<std::size_t> keep;
  keep.reserve(n / 2);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cz] = key(i);
    double nearest = std::numeric_limits<double>::infinity();
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dz = -1; dz <= 1; ++dz)
        if (auto it = front.find(pack(cx + dx, cz + dz)); it != front.end())
          nearest = std::min(nearest, it->second);
    if (f.position[3 * i + 1] - f.radius[i] <= nearest + 2.0 * r_max) keep.push_back(i);
  }
  return keep;
}

namespace {

// The grains drawn: in the side view with cull_hidden, those near the front
// (when y is the line of sight in the lab frame too), else all.
std::vector<std::size_t> shown_grains(const SceneGeometry& geometry, const FrameView& frame,
                                      const SnapshotStyle& style) {
  const bool gravity_in_xz = std::abs(geometry.gravity[1]) < 1e-12;
  if (style.view == "side" && style.cull_hidden && (gravity_in_xz || !style.lab_frame))
    return visible_from_front(frame);
  std::vector<std::size_t> shown(frame.size());
  for (std::size_t i = 0; i < frame.size(); ++i)
    shown[i] = i;
  return shown;
}

// The colour range: the style's, or 0 (or the least value, if negative) to the largest.
std::pair<double, double> color_range(const std::vector<double>& values,
                                      const std::vector<std::size_t>& free_grains,
                                      const SnapshotStyle& style) {
  if (style.range) return *style.range;
  double lo = 0, hi = 0;
  if (!free_grains.empty()) {
    lo = std::min(0.0, values[free_grains[0]]);
    for (std::size_t i : free_grains) {
      lo = std::min(lo, values[i]);
      hi = std::max(hi, values[i]);
    }
  }
  return {lo, hi};
}

// The box's 8 corners through the lab transform: its bounds in the lab frame.
std::array<double, 6> lab_bounds(const Box& box, vtkTransform* transform) {
  const double bounds[6] = {box.lo[0], box.hi[0], box.lo[1], box.hi[1], box.lo[2], box.hi[2]};
  std::array<double, 6> tb{1e300, -1e300, 1e300, -1e300, 1e300, -1e300};
  for (int corner = 0; corner < 8; ++corner) {
    double p[3] = {bounds[(corner & 1) ? 1 : 0], bounds[(corner & 2) ? 3 : 2],
                   bounds[(corner & 4) ? 5 : 4]};
    double q[3];
    transform->TransformPoint(p, q);
    for (int k = 0; k < 3; ++k) {
      tb[std::size_t(2 * k)] = std::min(tb[std::size_t(2 * k)], q[k]);
      tb[std::size_t(2 * k + 1)] = std::max(tb[std::size_t(2 * k + 1)], q[k]);
    }
  }
  return tb;
}

// Camera, in the lab frame: along +y for the side view, oblique otherwise.
vtkCamera* aim_camera(vtkRenderer* renderer, vtkTransform* transform, const Box& box, bool side) {
  double c[3] = {0.5 * (box.lo[0] + box.hi[0]), 0.5 * (box.lo[1] + box.hi[1]),
                 0.5 * (box.lo[2] + box.hi[2])};
  double cl[3];
  transform->TransformPoint(c, cl);
  vtkCamera* cam = renderer->GetActiveCamera();
  cam->SetFocalPoint(cl);
  if (side) {
    cam->SetPosition(cl[0], cl[1] - 1.0, cl[2]);
    cam->ParallelProjectionOn();
  } else {
    cam->SetPosition(cl[0] - 0.55, cl[1] - 1.1, cl[2] + 0.75);
  }
  cam->SetViewUp(0, 0, 1);
  return cam;
}

// The box fills the image: its x-z projection, leaving room for the
// annotations, in the side view; a zoom in perspective.
void fit_camera(Canvas& canvas, vtkRenderer* renderer, vtkCamera* cam, std::array<double, 6> tb,
                bool side) {
  renderer->ResetCamera(tb.data());
  if (side) {
    const double aspect = double(canvas.width()) / canvas.height();
    const double half_h = 0.5 * (tb[5] - tb[4]), half_w = 0.5 * (tb[1] - tb[0]);
    cam->SetParallelScale(1.12 * std::max(half_h, half_w / aspect));
  } else {
    cam->Zoom(1.25);
  }
  renderer->ResetCameraClippingRange(tb.data());
}

// The time, top left, and the colour bar, bottom right.
void annotate(Canvas& canvas, vtkRenderer* renderer, double time, const std::string& field,
              vtkScalarsToColors* lut) {
  vtkNew<vtkTextActor> text;
  text->SetInput(fmt::format("t = {:.3f} s", time).c_str());
  text->GetTextProperty()->SetFontSize(std::max(10, canvas.height() / 28));
  text->GetTextProperty()->SetColor(0, 0, 0);
  text->SetDisplayPosition(canvas.width() / 60, canvas.height() - canvas.height() / 14);
  renderer->AddActor2D(text);
  if (!lut) return;
  vtkNew<vtkScalarBarActor> bar;
  bar->SetLookupTable(lut);
  bar->SetTitle(field_label(field).c_str());
  bar->SetOrientationToHorizontal();
  bar->SetNumberOfLabels(5);
  bar->SetPosition(0.62, 0.02);
  bar->SetWidth(0.35);
  bar->SetHeight(0.11);
  bar->UnconstrainedFontSizeOn();
  for (auto* p : {bar->GetTitleTextProperty(), bar->GetLabelTextProperty()}) {
    p->SetColor(0, 0, 0);
    p->SetFontSize(std::max(9, canvas.height() / 36));
    p->ShadowOff();
    p->BoldOff();
    p->ItalicOff();
  }
  bar->SetLabelFormat("%.3g");
  renderer->AddActor2D(bar);
}

} // namespace

std::size_t draw_snapshot(Canvas& canvas, const SceneGeometry& geometry, const FrameView& frame,
                          const SnapshotStyle& style) {
  if (style.view != "side" && style.view != "perspective")
    throw std::invalid_argument("unknown view '" + style.view + "' (allowed: side, perspective)");
  vtkRenderer* renderer = canvas.fresh_renderer();
  const auto transform = lab_transform(geometry, style.lab_frame);
  const Box box = scene_box(geometry, frame);
  const bool side = style.view == "side";
  const std::vector<std::size_t> shown = shown_grains(geometry, frame, style);
  std::vector<std::size_t> free_grains, frozen_grains;
  for (std::size_t i : shown)
    (style.frozen_grey && frame.state[i] == 1 ? frozen_grains : free_grains).push_back(i);

  const std::vector<double> values = frame.field(style.field);
  const auto [lo, hi] = color_range(values, free_grains, style);
  const auto lut = make_color_map(style.color_map, lo, hi);
  auto add = [&](vtkSmartPointer<vtkActor> a) {
    if (!a) return;
    a->SetUserTransform(transform);
    renderer->AddActor(a);
  };
  if (!free_grains.empty()) add(grain_actor(frame, free_grains, &values, lut));
  if (!frozen_grains.empty()) add(grain_actor(frame, frozen_grains, nullptr, nullptr));

  vtkCamera* cam = aim_camera(renderer, transform, box, side);
  // Walls: a filled face only behind the grains (camera on the domain side
  // of it, seen face on), an outline for every wall.
  double pos[3];
  cam->GetPosition(pos);
  double pos_scene[3];
  transform->GetInverse()->TransformPoint(pos, pos_scene);
  for (const WallPlane& w : geometry.walls) {
    double side_of = 0;
    for (int k = 0; k < 3; ++k)
      side_of += (pos_scene[k] - w.point[std::size_t(k)]) * w.normal[std::size_t(k)];
    if (side_of > 0) add(wall_actor(w, box, true));
    add(wall_actor(w, box, false));
  }
  fit_camera(canvas, renderer, cam, lab_bounds(box, transform), side);
  if (style.annotate)
    annotate(canvas, renderer, frame.time, style.field, free_grains.empty() ? nullptr : lut.Get());
  return shown.size();
}

} // namespace hf::render
