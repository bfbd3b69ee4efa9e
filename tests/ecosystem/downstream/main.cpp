// Encodes a stickies::frame_t with the installed headers, decodes it and
// checks the fields came back; exit 0 and "downstream ok" when they did.
#include <stickies/frame_t.hpp>

#include <cstdio>
#include <vector>

int main() {
  stickies::frame_t in{};
  in.seq = 42;
  in.exposure_utime = 1700000000123456;
  in.width = 640;
  in.height = 480;
  in.transport = stickies::frame_t::TRANSPORT_INLINE;
  in.ring = "/stk_downstream";
  in.projector_corners[2][1] = 12.5;
  in.data = {1, 2, 3, 250};
  in.data_size = static_cast<int32_t>(in.data.size());
  std::vector<uint8_t> buf(in.getEncodedSize());
  if (in.encode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) {
    std::fprintf(stderr, "encode failed\n");
    return 1;
  }
  stickies::frame_t out;
  if (out.decode(buf.data(), 0, static_cast<int>(buf.size())) != static_cast<int>(buf.size())) {
    std::fprintf(stderr, "decode failed\n");
    return 1;
  }
  const bool same = out.seq == in.seq && out.exposure_utime == in.exposure_utime && out.width == 640 &&
                    out.height == 480 && out.transport == in.transport && out.ring == in.ring &&
                    out.projector_corners[2][1] == 12.5 && out.data == in.data;
  if (!same) {
    std::fprintf(stderr, "decoded frame_t differs from the encoded one\n");
    return 1;
  }
  std::printf("downstream ok: frame_t %d bytes, seq %lld\n", static_cast<int>(buf.size()),
              static_cast<long long>(out.seq));
  return 0;
}
