// SessionOptions' ranges.
#include "anv1/nao/session_options.hpp"

#include "anv1/core/validate.hpp"
#include "anv1/core/validate.hpp"

namespace anv1::nao {

void SessionOptions::validate(const std::string& prefix) const {
  require_ms_in(prefix + ".connect_timeout", connect_timeout, 1, 600000);
  require_ms_in(prefix + ".call_timeout", call_timeout, 1, 600000);
  require_in(prefix + ".max_message_bytes", max_message_bytes, std::uint32_t{1024}, std::uint32_t{1} << 30);
}

}  // namespace anv1::nao
