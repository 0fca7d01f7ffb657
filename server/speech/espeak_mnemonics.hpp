#pragma once
// espeak-ng's phoneme mnemonics for voice cmn-latn-pinyin and the fayin phoneme ids each one realizes.
//
// Observed with espeak-ng 1.51 (Debian 12) on all 416 Mandarin syllables of Unihan's kMandarin, in all
// five tones. One espeak phoneme may cover several of ours (the diphthong "Au" is A u, "uei" is u e i);
// one mnemonic may stand for different ids by context ("@" is @ in "en" but e in "de" and "eng"; "A"
// and "a" both occur for a and A). espeak also inserts glides that fayin does not segment: j before
// ya/ye/yi/you..., w before wu/wen/weng, ; before yu/yun, and in hun/kun/tun a w before "u@". The same
// j and w are fayin's medial i and u in jiao, yao, gua, wo ("tS; j Au", "k w A"), so a glide may either
// match i/u/v or be dropped; the alignment decides.
#include <span>
#include <string_view>

namespace fayin::speech {

// One reading of an espeak mnemonic: the fayin phoneme ids (space-separated, 1 to 3) it covers.
struct EspeakMnemonic {
  std::string_view mnemonic;  // "ts.", "Au", "uei"
  std::string_view phonemes;  // "zh", "A u", "u e i"
};

// Every reading, grouped by mnemonic; a mnemonic with several readings appears once per reading.
std::span<const EspeakMnemonic> espeak_mnemonics();

// espeak's inserted glides j, w and ; (the ü onset), which the alignment may drop.
bool is_espeak_glide(std::string_view name);

// Events that are not speech sounds: the syllable boundary "_|", pauses, language switches such as
// "(en)" and "(cmn)", and kClauseEndEvent.
bool is_espeak_marker(std::string_view name);

// Markers after which the sound stops: the pauses "_:", "_" ... (every "_" name except the boundary
// "_|" and the language switch "_^_") and kClauseEndEvent.
bool is_espeak_pause(std::string_view name);

}  // namespace fayin::speech
