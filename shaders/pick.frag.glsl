#version 330
// The joint slot + 1 (0 is the background), written to a one-channel float target (exact for
// any realistic number of joints; a float target clears portably, an integer one does not).
flat in int v_joint;
out float f_id;

void main() {
    f_id = float(v_joint + 1);
}
