// The client's address behind a trusted proxy (http/forwarded.hpp): only a trusted peer's X-Forwarded-For is
// read, and only its last entry, the one the proxy appended.
#include "http/forwarded.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace fayin::http {
namespace {

TEST(Forwarded, CanonicalAddressesOfBothFamilies) {
  EXPECT_EQ(canonical_address("127.0.0.1"), "127.0.0.1");
  EXPECT_EQ(canonical_address("2001:DB8:0:0::1"), "2001:db8::1");
  EXPECT_EQ(canonical_address("::ffff:10.0.0.1"), "::ffff:10.0.0.1");
  for (const char* bad : {"", "localhost", "10.0.0", "10.0.0.256", "10.0.0.1:80", " 10.0.0.1", "[::1]", "unknown", "1.2.3.4\n"})
    EXPECT_FALSE(canonical_address(bad)) << bad;
  EXPECT_FALSE(canonical_address(std::string(100, '1')));
}

TEST(Forwarded, ATrustedProxyIsBelievedAboutTheEntryItAppended) {
  const std::vector<std::string> trusted = {"127.0.0.1", "::1"};
  EXPECT_EQ(client_address("127.0.0.1", "198.51.100.7", trusted), "198.51.100.7");
  EXPECT_EQ(client_address("::1", "2001:DB8::7", trusted), "2001:db8::7");
  // A client that sends its own X-Forwarded-For gets the proxy's entry appended after it: only that one counts.
  EXPECT_EQ(client_address("127.0.0.1", "203.0.113.1, 10.9.9.9,198.51.100.7 ", trusted), "198.51.100.7");
}

TEST(Forwarded, AnyOtherPeerOrAnUnreadableEntryKeepsThePeer) {
  const std::vector<std::string> trusted = {"127.0.0.1"};
  EXPECT_EQ(client_address("192.0.2.5", "198.51.100.7", trusted), "192.0.2.5") << "a peer that is not the proxy is not believed";
  EXPECT_EQ(client_address("127.0.0.1", "198.51.100.7", {}), "127.0.0.1") << "no trusted proxy: the header is ignored";
  EXPECT_EQ(client_address("127.0.0.1", "", trusted), "127.0.0.1");
  EXPECT_EQ(client_address("127.0.0.1", "198.51.100.7, unknown", trusted), "127.0.0.1");
  EXPECT_EQ(client_address("127.0.0.1", "198.51.100.7,", trusted), "127.0.0.1");
}

}  // namespace
}  // namespace fayin::http
