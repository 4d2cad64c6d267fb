#include "lookahead/control/sum_reference.h"

#include <utility>

#include "lookahead/core/validation.h"

namespace lookahead {

SumReference::SumReference(std::vector<std::shared_ptr<const Reference>> terms)
    : terms_(std::move(terms)) {
  constexpr const char* kContext = "SumReference";
  if (terms_.empty()) ThrowInvalidArgument(kContext, "terms size", "0", ">= 1");
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (terms_[i] == nullptr) {
      ThrowInvalidArgument(kContext, "terms[" + std::to_string(i) + "]", "null", "non-null");
    }
  }
  const int k = terms_.front()->dimension();
  for (std::size_t i = 1; i < terms_.size(); ++i) {
    RequireDimension(kContext, "terms[" + std::to_string(i) + "] dimension",
                     terms_[i]->dimension(), k);
  }
  scratch_.resize(k);
}

void SumReference::Value(double t, VectorRef r) const {
  terms_.front()->Value(t, r);
  for (std::size_t i = 1; i < terms_.size(); ++i) {
    terms_[i]->Value(t, scratch_);
    r += scratch_;
  }
}

void SumReference::Derivative(double t, VectorRef r_dot) const {
  terms_.front()->Derivative(t, r_dot);
  for (std::size_t i = 1; i < terms_.size(); ++i) {
    terms_[i]->Derivative(t, scratch_);
    r_dot += scratch_;
  }
}

std::string SumReference::Describe() const {
  std::string text = "sum(";
  for (std::size_t i = 0; i < terms_.size(); ++i) {
    if (i > 0) text += " + ";
    text += terms_[i]->Describe();
  }
  return text + ")";
}

}  // namespace lookahead
