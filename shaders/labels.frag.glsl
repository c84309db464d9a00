#version 330
// R: the mask id (body * slots + slot + 1; 0 is the background), G: camera depth in metres.
// A float target: exact for ids below 2^24, and it clears portably (an integer one does not).
flat in int v_id;
in float v_depth;
out vec2 f_label;

void main() {
    f_label = vec2(float(v_id), v_depth);
}
