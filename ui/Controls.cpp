#include "Controls.hpp"

#include <imgui.h>

#include <fmt/core.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace hf::ui {
namespace {

const char* const kFields[] = {"speed", "vx", "vy", "vz", "radius", "id", "state"};

std::vector<float> values(const steer::Session& s, const std::string& name, double scale) {
  std::vector<float> out;
  if (const Series* v = s.series(name)) {
    out.reserve(v->value.size());
    for (double x : v->value)
      out.push_back(static_cast<float>(x * scale));
  }
  return out;
}

void plot(const steer::Session& s, const char* label, const std::string& name, double scale,
          const char* unit) {
  const std::vector<float> v = values(s, name, scale);
  const std::string overlay = v.empty() ? "" : fmt::format("{:.3g} {}", v.back(), unit);
  ImGui::PlotLines(label, v.data(), static_cast<int>(v.size()), 0, overlay.c_str(), 0.0f,
                   v.empty() ? 1.0f : std::max(1e-6f, *std::max_element(v.begin(), v.end())),
                   ImVec2(0, 70));
}

void image(const GlWindow::Texture& t, float width) {
  if (t.id == 0 || t.width == 0) return;
  const float h = width * static_cast<float>(t.height) / static_cast<float>(t.width);
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<std::uintptr_t>(t.id)), ImVec2(width, h));
}

} // namespace

void send(steer::Session& s, const steer::Command& c, ControlState& state) {
  try {
    s.apply(c);
    state.status.clear();
  } catch (const std::exception& e) {
    state.status = e.what();
  }
}

void sync(const steer::Session& s, ControlState& state) {
  state.rate = static_cast<float>(s.hopper_rate());
  state.gap_mm = static_cast<float>(s.wall_gap() * 1e3);
  state.tilt = static_cast<float>(s.tilt_deg());
  state.auto_range = !s.color_range().has_value();
}

void draw_controls(steer::Session& s, ControlState& state) {
  const auto& lim = s.limits();
  const ImGuiWindowFlags fixed =
      ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(340, ImGui::GetIO().DisplaySize.y));
  ImGui::Begin("heapflow", nullptr, fixed);
  ImGui::Text("%s", s.scene().name.c_str());
  ImGui::Text("t = %.3f s, step %lld", s.sim().time(),
              static_cast<long long>(s.sim().step_count()));
  ImGui::Text("%zu grains, wall at %.2f mm", s.sim().particles().count_free(),
              s.wall_position() * 1e3);
  if (!state.rate_text.empty()) ImGui::TextUnformatted(state.rate_text.c_str());
  ImGui::Separator();
  if (ImGui::Button(s.running() ? "Pause" : "Run"))
    send(s, s.running() ? steer::Command{steer::Pause{}} : steer::Command{steer::Resume{}}, state);
  ImGui::SameLine();
  if (ImGui::Button("Step")) send(s, steer::Step{state.step_count}, state);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(80);
  ImGui::InputInt("steps", &state.step_count, 0);
  state.step_count = std::max(1, state.step_count);
  ImGui::SameLine();
  if (ImGui::Button("Reset")) {
    send(s, steer::Reset{}, state);
    sync(s, state);
  }
  ImGui::Separator();
  ImGui::SliderFloat("Q_in [/s/mm]", &state.rate, 0.0f, static_cast<float>(lim.rate_max), "%.1f");
  if (ImGui::IsItemDeactivatedAfterEdit()) send(s, steer::SetHopperRate{state.rate}, state);
  ImGui::SliderFloat("W [mm]", &state.gap_mm, static_cast<float>(lim.gap_min * 1e3),
                     static_cast<float>(lim.gap_max * 1e3), "%.2f");
  if (ImGui::IsItemDeactivatedAfterEdit()) send(s, steer::SetWallGap{state.gap_mm * 1e-3}, state);
  ImGui::SliderFloat("tilt [deg]", &state.tilt, 0.0f, static_cast<float>(lim.tilt_max), "%.1f");
  if (ImGui::IsItemDeactivatedAfterEdit()) send(s, steer::SetTilt{state.tilt}, state);
  ImGui::Separator();
  int field = static_cast<int>(std::find(std::begin(kFields), std::end(kFields), s.color_field()) -
                               std::begin(kFields));
  if (ImGui::Combo("colour", &field, kFields, IM_ARRAYSIZE(kFields)))
    send(s, steer::SetColorField{kFields[field]}, state);
  if (ImGui::Checkbox("auto range", &state.auto_range) && state.auto_range)
    send(s, steer::SetColorRange{}, state);
  if (!state.auto_range) {
    ImGui::InputFloat("from", &state.range_lo);
    ImGui::InputFloat("to", &state.range_hi);
    if (ImGui::Button("Apply range"))
      send(s, steer::SetColorRange{std::make_pair(double(state.range_lo), double(state.range_hi))},
           state);
  }
  if (ImGui::Button("Save snapshot")) state.save_snapshot = true;
  ImGui::Separator();
  // A_t as `analyse` fits it: from the coarse-grained fields when the scene
  // has them, with the grain count (the second method) beside it.
  const std::string area = s.heap_area_name();
  plot(s, area == "heap_area_m2" ? "A_t [cm^2]" : "A_t fields [cm^2]", area, 1e4, "cm^2");
  if (area != "heap_area_m2") plot(s, "A_t count [cm^2]", "heap_area_m2", 1e4, "cm^2");
  plot(s, "m_out [kg]", "m_out_kg", 1.0, "kg");
  plot(s, "Q_out [kg/s]", "q_out_kg_per_s", 1.0, "kg/s");
  if (ImGui::Button("Analyse growth")) {
    send(s, steer::AnalyseGrowth{}, state);
    state.growth_changed = true;
  }
  const auto& g = s.growth();
  if (g.fit)
    ImGui::Text("tau = %.3g s, A_inf = %.3g cm^2\nR^2 = %.4f (%zu samples)", g.fit->tau_s,
                g.fit->a_inf_m2 * 1e4, g.fit->r2, g.samples);
  else if (!g.error.empty())
    ImGui::TextWrapped("no fit: %s", g.error.c_str());
  if (!state.status.empty()) ImGui::TextWrapped("%s", state.status.c_str());
  ImGui::End();

  const ImVec2 size = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(340, 0));
  ImGui::SetNextWindowSize(ImVec2(size.x - 340, size.y));
  ImGui::Begin("scene", nullptr, fixed | ImGuiWindowFlags_NoTitleBar);
  image(state.scene, size.x - 360);
  if (s.growth().fit || !s.growth().error.empty()) image(state.chart, 0.5f * (size.x - 360));
  ImGui::End();
}

} // namespace hf::ui
