# tests of ui/charts/
