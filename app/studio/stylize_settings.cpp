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
  t.input_style = s.input_style;
  t.content = s.content;
  t.labels_from_file_name = s.labels_from_file_name;
  t.detected_style = s.detected_style;
  t.detected_content = s.detected_content;
  t.detected_style_share = s.detected_style_share;
  t.detected_content_share = s.detected_content_share;
  t.detected_style_uncertain = s.detected_style_uncertain;
  t.detected_content_uncertain = s.detected_content_uncertain;
  t.detected_uncertain_reason = s.detected_uncertain_reason;
  t.style_a = s.style_a;
  t.alpha = s.alpha;
  t.style_b = s.style_b;
  t.mix = s.mix;
  t.use_curve = s.use_curve;
  t.curve_keys = s.curve_keys;
  t.foot_lock = s.foot_lock;
  t.joint_map = s.joint_map;
  return t;
}

void apply_take_settings(const TakeSettings& t, StyleSettings& s) {
  s.input_style = t.input_style;
  s.content = t.content;
  s.labels_from_file_name = t.labels_from_file_name;
  s.detected_style = t.detected_style;
  s.detected_content = t.detected_content;
  s.detected_style_share = t.detected_style_share;
  s.detected_content_share = t.detected_content_share;
  s.detected_style_uncertain = t.detected_style_uncertain;
  s.detected_content_uncertain = t.detected_content_uncertain;
  s.detected_uncertain_reason = t.detected_uncertain_reason;
  s.style_a = t.style_a;
  s.alpha = t.alpha;
  s.style_b = t.style_b;
  s.mix = t.mix;
  s.use_curve = t.use_curve;
  s.curve_keys = t.curve_keys;
  s.foot_lock = t.foot_lock;
  s.joint_map = t.joint_map;
}

}  // namespace styleerd::studio
