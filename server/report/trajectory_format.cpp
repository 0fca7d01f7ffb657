#include "report/trajectory_format.hpp"
#include "report/svg.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "text/front_end.hpp"

namespace fayin::report {
namespace {

// Rounds to 3 decimals: 1 µm for positions in mm, 1 ms for times in s.
double thousandths(double v) { return std::round(v * 1000.0) / 1000.0; }

// The phoneme sounding at each frame ("sil" in silence), walking the timeline once.
std::vector<std::string_view> frame_labels(const synth::Timeline& timeline, const std::vector<double>& times_s) {
  std::vector<std::string_view> labels;
  labels.reserve(times_s.size());
  std::size_t k = 0;
  for (double t : times_s) {
    while (k < timeline.phonemes.size() && timeline.phonemes[k].end_s <= t) ++k;
    const bool inside = k < timeline.phonemes.size() && timeline.phonemes[k].start_s <= t;
    labels.push_back(inside ? std::string_view(timeline.phonemes[k].phoneme) : std::string_view("sil"));
  }
  return labels;
}

std::string pinyin_of(const pipeline::Utterance& u) { return text::to_tone_numbered(u.syllables); }

// The text as one line: control characters (a newline would end a CSV comment) become spaces.
std::string one_line(std::string_view s) {
  std::string out(s);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  return out;
}

// Plot layout, px.
constexpr double kPlotWidth = 960;
constexpr double kPanelHeight = 120;
constexpr double kMarginLeft = 150;
constexpr double kMarginRight = 20;
constexpr double kMarginTop = 70;
constexpr double kPanelGap = 14;
constexpr const char* kAxisColours[synth::kAxisCount] = {"#1f77b4", "#2ca02c", "#d62728"};

}  // namespace

std::expected<TrajectoryFormat, std::string> parse_trajectory_format(std::string_view name) {
  if (name == "csv") return TrajectoryFormat::csv;
  if (name == "json") return TrajectoryFormat::json;
  if (name == "svg") return TrajectoryFormat::svg;
  return std::unexpected("format '" + std::string(name) + "' is not one of csv, json, svg");
}

std::string provenance_note(const synth::Speaker& speaker) {
  if (speaker.provenance == synth::Provenance::estimate)
    return "speaker " + speaker.id + ": targets are ENGINEERING ESTIMATES, not measurements";
  return "speaker " + speaker.id + ": targets imported from EMA recordings";
}

void write_csv(std::ostream& out, const TrajectoryReport& r) {
  const pipeline::Utterance& u = r.utterance;
  const synth::Trajectories& traj = u.trajectories;
  out << "# fayin synth: " << one_line(r.text) << " (" << pinyin_of(u) << ")\n";
  out << "# " << provenance_note(r.speaker) << "\n";
  out << "# model " << synth::to_string(r.model) << ", " << traj.fps << " fps, timing " << pipeline::to_string(u.timing) << ", duration "
      << fmt::format("{:.3f}", u.timeline.duration_s) << " s; positions in mm, head frame (x anterior, y left, z up)\n";
  out << "# timeline: phoneme start_s end_s key_s syllable\n";
  for (const synth::TimedPhoneme& p : u.timeline.phonemes)
    out << fmt::format("# {}\t{:.3f}\t{:.3f}\t{:.3f}\t{}\n", p.phoneme, p.start_s, p.end_s, p.key_s, p.syllable);
  out << "time_s,phoneme";
  for (const synth::SensorInfo& s : synth::articulatory_sensors()) {
    for (std::string_view axis : synth::kAxisNames) out << ',' << s.role << '.' << axis;
  }
  out << '\n';
  const std::vector<std::string_view> labels = frame_labels(u.timeline, traj.time_s);
  for (std::size_t i = 0; i < traj.frame_count(); ++i) {
    const synth::Pose pos = traj.position_mm(i);
    out << fmt::format("{:.4f},{}", traj.time_s[i], labels[i]);
    for (int s = 0; s < synth::kSensorCount; ++s) {
      for (int a = 0; a < synth::kAxisCount; ++a) out << fmt::format(",{:.3f}", pos(s, a));
    }
    out << '\n';
  }
}

nlohmann::json syllables_json(const std::vector<text::Syllable>& syllables) {
  nlohmann::json out = nlohmann::json::array();
  for (const text::Syllable& s : syllables)
    out.push_back({{"source", s.source},
                   {"column", s.column},
                   {"pinyin", s.pinyin},
                   {"initial", s.initial},
                   {"final", s.final_name},
                   {"tone", s.tone},
                   {"phonemes", s.phonemes}});
  return out;
}

void write_json(std::ostream& out, const TrajectoryReport& r) {
  using nlohmann::json;
  const pipeline::Utterance& u = r.utterance;
  const synth::Trajectories& traj = u.trajectories;
  json doc;
  doc["text"] = r.text;
  doc["speaker"] = {{"id", r.speaker.id},
                    {"name", r.speaker.name},
                    {"provenance", synth::to_string(r.speaker.provenance)},
                    {"estimated", r.speaker.provenance == synth::Provenance::estimate},
                    {"note", provenance_note(r.speaker)}};
  doc["model"] = synth::to_string(r.model);
  doc["fps"] = traj.fps;
  doc["timing"] = pipeline::to_string(u.timing);
  doc["duration_s"] = thousandths(u.timeline.duration_s);
  doc["units"] = "mm, head frame: x anterior, y left, z up";
  doc["syllables"] = syllables_json(u.syllables);
  json timeline = json::array();
  for (const synth::TimedPhoneme& p : u.timeline.phonemes)
    timeline.push_back({{"phoneme", p.phoneme},
                        {"start_s", thousandths(p.start_s)},
                        {"end_s", thousandths(p.end_s)},
                        {"key_s", thousandths(p.key_s)},
                        {"syllable", p.syllable}});
  doc["timeline"] = std::move(timeline);
  json sensors = json::array();
  for (const synth::SensorInfo& s : synth::articulatory_sensors()) sensors.push_back({{"role", s.role}, {"label", s.label}});
  doc["sensors"] = std::move(sensors);
  doc["warnings"] = u.warnings;
  // Frames are streamed after the header fields, so a long clip is never held as one JSON tree.
  std::string head = doc.dump();
  head.pop_back();  // the closing brace
  out << head << ",\"frames\":[";
  const std::vector<std::string_view> labels = frame_labels(u.timeline, traj.time_s);
  for (std::size_t i = 0; i < traj.frame_count(); ++i) {
    const synth::Pose pos = traj.position_mm(i);
    out << (i ? "," : "") << fmt::format(R"({{"t":{},"phoneme":{},"positions_mm":[)", thousandths(traj.time_s[i]), json(labels[i]).dump());
    for (int s = 0; s < synth::kSensorCount; ++s)
      out << (s ? "," : "") << fmt::format("[{},{},{}]", thousandths(pos(s, 0)), thousandths(pos(s, 1)), thousandths(pos(s, 2)));
    out << "]}";
  }
  out << "]}\n";
}

void write_svg(std::ostream& out, const TrajectoryReport& r) {
  const pipeline::Utterance& u = r.utterance;
  const synth::Trajectories& traj = u.trajectories;
  const double duration = std::max(u.timeline.duration_s, 1e-3);
  const double plot_w = kPlotWidth - kMarginLeft - kMarginRight;
  const double height = kMarginTop + synth::kSensorCount * (kPanelHeight + kPanelGap) + 40;
  // One scale for every panel so that movements compare across sensors.
  double extent = 1.0;
  for (const synth::Pose& d : traj.displacement_mm) extent = std::max(extent, d.cwiseAbs().maxCoeff());
  extent = std::ceil(extent);
  auto x_of = [&](double t) { return kMarginLeft + plot_w * t / duration; };

  out << fmt::format(R"(<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" font-family="sans-serif" font-size="12">)",
                     kPlotWidth, height)
      << '\n';
  out << R"(<rect width="100%" height="100%" fill="white"/>)" << '\n';
  out << fmt::format(R"(<text x="{}" y="20" font-size="15">{} ({}) — model {}, timing {}</text>)", kMarginLeft,
                     xml_escape(one_line(r.text)), xml_escape(pinyin_of(u)), synth::to_string(r.model), pipeline::to_string(u.timing))
      << '\n';
  out << fmt::format(R"(<text x="{}" y="38" fill="#a00">{}</text>)", kMarginLeft, xml_escape(provenance_note(r.speaker))) << '\n';
  out << fmt::format(R"(<text x="{}" y="56">displacement from rest, mm (±{:.0f}); x blue, y green, z red</text>)", kMarginLeft, extent)
      << '\n';
  const double bottom = kMarginTop + synth::kSensorCount * (kPanelHeight + kPanelGap) - kPanelGap;
  for (const synth::TimedPhoneme& p : u.timeline.phonemes) {
    out << fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#ccc"/>)", x_of(p.start_s), kMarginTop, bottom) << '\n';
    out << fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle">{}</text>)", x_of(p.key_s), kMarginTop - 4, xml_escape(p.phoneme))
        << '\n';
  }
  for (int s = 0; s < synth::kSensorCount; ++s) {
    const double top = kMarginTop + s * (kPanelHeight + kPanelGap);
    const double mid = top + kPanelHeight / 2;
    const synth::SensorInfo& info = synth::articulatory_sensors()[s];
    out << fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#888"/>)", kMarginLeft, top, plot_w, kPanelHeight)
        << '\n';
    out << fmt::format(R"(<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#eee"/>)", kMarginLeft, mid, kMarginLeft + plot_w, mid) << '\n';
    out << fmt::format(R"(<text x="8" y="{:.1f}">{} ({})</text>)", mid + 4, info.role, info.label) << '\n';
    for (int a = 0; a < synth::kAxisCount; ++a) {
      out << fmt::format(R"(<polyline fill="none" stroke="{}" stroke-width="1.5" points=")", kAxisColours[a]);
      for (std::size_t i = 0; i < traj.frame_count(); ++i) {
        const double y = mid - (kPanelHeight / 2 - 4) * traj.displacement_mm[i](s, a) / extent;
        out << fmt::format("{:.1f},{:.1f} ", x_of(traj.time_s[i]), y);
      }
      out << "\"/>\n";
    }
  }
  out << fmt::format(R"(<text x="{}" y="{:.0f}">0 s</text><text x="{}" y="{:.0f}" text-anchor="end">{:.3f} s</text>)", kMarginLeft,
                     bottom + 18, kMarginLeft + plot_w, bottom + 18, duration)
      << "\n</svg>\n";
}

}  // namespace fayin::report
