// The link check of one engine layer (engine/CMakeLists.txt): linked with every object of
// the layer and the layers below it, so a call into a higher layer fails to link.
int main() {
  return 0;
}
