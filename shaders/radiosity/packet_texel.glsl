// Where texel t of a packet image is (src/radiosity/packets.rs): images
// PACKET_ROW texels wide, texel t at (t % PACKET_ROW, t / PACKET_ROW). The
// packed weights and columns (packets.comp, gather_packets.comp), the row
// blocks (blocks.glsl, gather_blocks.comp) and x in its image
// (average.glsl) are laid out alike.
// PACKET_ROW_BITS: packets.rs's PACKET_ROW_BITS.
#define PACKET_ROW_BITS 12
ivec2 packet_texel(uint t) {
    return ivec2(t & ((1u << PACKET_ROW_BITS) - 1u), t >> PACKET_ROW_BITS);
}
