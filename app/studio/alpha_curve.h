// Editing the alpha curve on the timeline: keys of StyleCurve (core/model/stylizer.h), kept
// sorted by time, alpha in [0, 1]. The evaluation itself is StyleCurve::alpha_at; this adds
// what the editor's timeline does to keys.
#pragma once

#include <vector>

#include "core/model/stylizer.h"

namespace styleerd::studio {

// Two keys closer than this (seconds) are the same key.
constexpr double kKeyMergeSeconds = 1e-3;

// Adds a key (alpha clamped to [0, 1]) or replaces the one at the same time; returns its index.
int add_key(std::vector<AlphaKey>& keys, double time_seconds, float alpha);

// Moves key `index` to a new time and alpha, keeping the keys sorted; a key that lands on
// another one replaces it. Returns the key's new index, or -1 for a bad index.
int move_key(std::vector<AlphaKey>& keys, int index, double time_seconds, float alpha);

// Removes key `index`; false for a bad index.
bool remove_key(std::vector<AlphaKey>& keys, int index);

// The index of the key nearest to time_seconds within max_distance_seconds, or -1.
int find_key(const std::vector<AlphaKey>& keys, double time_seconds, double max_distance_seconds);

// alpha at a time, piecewise linear, held before the first and after the last key;
// `fallback` when there are no keys. Same rule as StyleCurve::alpha_at.
float evaluate_keys(const std::vector<AlphaKey>& keys, double time_seconds, float fallback);

}  // namespace styleerd::studio
