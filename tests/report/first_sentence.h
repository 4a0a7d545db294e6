// A finding's first sentence and its length in words, for the checks that each finding
// leads with its result in one short sentence (issue 29: at most about 40 words).
#pragma once

#include <cctype>
#include <sstream>
#include <string>

namespace washboard::testing {

inline constexpr int kFirstSentenceWords = 40;
// A finding's paragraph (its lead, perhaps a short second sentence); the rest is a list.
inline constexpr int kParagraphWords = 60;

// Up to the first ". " (or "! ", "? ") followed by a capital, a digit-free quote or the
// end, that does not end an abbreviation ("Fig.", "e.g.", "i.e.", "cf.", "Eq.").
inline std::string first_sentence(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '.' && c != '!' && c != '?') continue;
    const bool end = i + 1 == text.size();
    if (!end && !(text[i + 1] == ' ' && i + 2 < text.size() &&
                  (std::isupper(static_cast<unsigned char>(text[i + 2])) || text[i + 2] == '"')))
      continue;
    bool abbreviation = false;
    for (const char* a : {"Fig", "e.g", "i.e", "cf", "Eq", "al"}) {
      const std::string s(a);
      if (i >= s.size() && text.compare(i - s.size(), s.size(), s) == 0) abbreviation = true;
    }
    if (!abbreviation) return text.substr(0, i + 1);
  }
  return text;
}

inline int word_count(const std::string& text) {
  std::istringstream in(text);
  std::string word;
  int n = 0;
  while (in >> word) ++n;
  return n;
}

}  // namespace washboard::testing
