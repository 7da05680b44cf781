#include "app/studio/stylize_settings.h"

namespace styleerd::studio {

StyleCurve style_curve(const StyleSettings& s) {
  StyleControl control;
  control.style_a = s.style_a;
  control.alpha = s.alpha;
  control.style_b = s.style_b;
  control.mix = s.style_b >= 0 ? s.mix : 0.0f;
  StyleCurve curve = StyleCurve::constant(control);
  if (s.use_curve && !s.curve_keys.empty()) curve.keys = s.curve_keys;
  return curve;
}

PipelineSettings pipeline_settings(const StyleSettings& s) {
  PipelineSettings settings;
  settings.curve = style_curve(s);
  settings.online = s.online;
  settings.foot_lock = s.foot_lock;
  settings.follow_stride = s.follow_stride;
  settings.smooth_output = s.smooth_output;
  settings.input_residual = s.input_residual;
  settings.via_neutral = s.via_neutral;
  settings.lock_own_stance = s.lock_own_stance;
  settings.feet_follow_input = s.feet_follow_input;
  return settings;
}

LabelRequest label_request(const StyleSettings& s, bool style_given, bool content_given,
                           const std::string& file_name) {
  LabelRequest request;
  request.style = style_given ? s.input_style : -1;
  request.content = content_given ? s.content : -1;
  request.file_name = file_name;
  return request;
}

TakeSettings take_settings(const StyleSettings& s) {
  TakeSettings t;
  static_cast<TakeEdits&>(t) = s;
  static_cast<LabelOrigin&>(t) = s;
  t.joint_map = s.joint_map;
  return t;
}

void apply_take_settings(const TakeSettings& t, StyleSettings& s) {
  static_cast<TakeEdits&>(s) = t;
  static_cast<LabelOrigin&>(s) = t;
  s.joint_map = t.joint_map;
}

}  // namespace styleerd::studio
