# tests of ui/widgets/
