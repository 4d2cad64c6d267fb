#include "lookahead/io/file_name_slug.h"

#include <cctype>

#include "lookahead/io/text_digest.h"

namespace lookahead {

std::string FileNameSlug(const std::string& label) {
  std::string slug;
  for (char ch : label) {
    if (std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-') {
      slug += ch;
    } else if (ch == ',' || ch == ';' || ch == '(' || ch == ')') {
      if (!slug.empty() && slug.back() != '_') slug += '_';
    }
  }
  while (!slug.empty() && slug.back() == '_') slug.pop_back();
  if (slug.empty()) return "case";
  if (slug.size() <= kMaxFileNameSlugLength) return slug;
  // The hash of the label, not of the slug: labels that differ only in dropped characters
  // still get two names.
  const std::string digest = SweepTextDigest(label);
  return slug.substr(0, kMaxFileNameSlugLength - digest.size() - 1) + "_" + digest;
}

}  // namespace lookahead
