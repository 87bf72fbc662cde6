# tests of ui/render/
