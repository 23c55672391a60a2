// Who may talk to glint view: the token printed with the URL (in the query,
// a cookie or an Authorization header), and a Host header that names this
// machine, so a page from elsewhere can neither read the server nor reach
// it through a DNS name rebound to 127.0.0.1.
#pragma once

#include <string>

#include "tools/scene/access_token.h"

namespace glint::view {

// The cookie that carries the token after the first load.
inline constexpr const char* kTokenCookie = "glint_view_token";

using glint::random_token;
using glint::same_token;

// The value of cookie `name` in a Cookie header ("a=1; b=2"), or "".
std::string cookie_value(const std::string& cookie_header, const std::string& name);

// The token an "Authorization: Bearer TOKEN" header carries, or "".
std::string bearer_token(const std::string& authorization_header);

// The Set-Cookie value that keeps the token for later requests.
std::string token_cookie(const std::string& token);

// Whether a Host header may reach the server: localhost, 127.0.0.1 or [::1]
// (any port); with `any_address` (--host was given) also any IP literal
// and `bound_host`. A DNS name is refused: only a name can be rebound.
bool allowed_host(const std::string& host_header, bool any_address, const std::string& bound_host);

// Whether an Origin header (sent by browsers on cross-origin requests and
// on POST) is this server's own: "http://" and an allowed host. An absent
// Origin is allowed; the token still has to be there.
bool allowed_origin(const std::string& origin_header, bool any_address, const std::string& bound_host);

// Whether `host` (what --host names) is a loopback address.
bool is_loopback(const std::string& host);

}  // namespace glint::view
