#include "speech/espeak_mnemonics.hpp"

#include "speech/espeak.hpp"

namespace fayin::speech {
namespace {

constexpr EspeakMnemonic kMnemonics[] = {
    // the 21 initials and the velar coda; espeak writes unaspirated stops as voiceless IPA-like
    // letters and marks aspiration with h
    {"p", "b"},
    {"ph", "p"},
    {"m", "m"},
    {"f", "f"},
    {"t", "d"},
    {"th", "t"},
    {"n", "n"},  // initial and alveolar coda alike
    {"l", "l"},
    {"k", "g"},
    {"kh", "k"},
    {"X", "h"},
    {"tS;", "j"},
    {"tS;h", "q"},
    {"S;", "x"},
    {"ts.", "zh"},
    {"ts.h", "ch"},
    {"s.", "sh"},
    {"z.", "r"},
    {"ts", "z"},
    {"tsh", "c"},
    {"s", "s"},
    {"N", "ng"},
    // monophthongs
    {"A", "a"},  // ma, ba, wa
    {"A", "A"},  // ang, wang
    {"a", "a"},  // an, ban, guan
    {"a", "A"},  // bang, guang
    {"E", "E"},
    {"o", "o"},
    {"o-", "e"},  // ge, he, e; also shun's "o-" stands where @ is expected (substituted)
    {"@", "@"},   // en, ben
    {"@", "e"},   // de, ne, le, eng, beng
    {"i", "i"},
    {"u", "u"},
    {"y", "v"},
    {"yi", "v"},  // qun
    {"y@", "v"},  // jun, xun, yun: the ü before the coda n
    {"i[", "ii"},
    {"i.", "iii"},
    {"@r", "er"},  // er and the erhua suffix
    // diphthongs and triphthongs: one espeak phoneme, several fayin segments
    {"ai", "a i"},
    {"ei", "e i"},
    {"Au", "A u"},
    {"ou", "o u"},
    {"iA", "i a"},  // ya, jia
    {"iA", "i A"},  // yang, jiang
    {"iE", "i E"},
    {"io", "i o"},  // yo
    {"ua", "u a"},  // duan, huan
    {"uo", "u o"},
    {"u@", "u @"},  // dun, wen
    {"u@", "u e"},  // weng
    {"yE", "v E"},
    {"y&", "v E"},  // yuan, juan
    {"ong", "u ng"},
    {"yu", "i u"},  // yong: "yu N"
    {"y", "i u"},   // jiong, xiong: "tS; y N"
    {"iou", "i o u"},
    {"uai", "u a i"},
    {"uei", "u e i"},
    // glides: fayin's medial when there is one (jiao, gua), otherwise dropped (yi, wu, you, yu)
    {"j", "i"},
    {"w", "u"},
    {";", "v"},
};

}  // namespace

std::span<const EspeakMnemonic> espeak_mnemonics() { return kMnemonics; }

bool is_espeak_glide(std::string_view name) { return name == "j" || name == "w" || name == ";"; }

bool is_espeak_marker(std::string_view name) {
  return name.empty() || name.front() == '_' || name.front() == '(' || name == kClauseEndEvent;
}

bool is_espeak_pause(std::string_view name) {
  // "_^_" is espeak's language switch, not a pause.
  return (name.starts_with('_') && name != "_|" && name != "_^_") || name == kClauseEndEvent;
}

}  // namespace fayin::speech
