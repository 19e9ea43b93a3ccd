# server/learn: Sarsa action values over postures and Softmax (Boltzmann) selection that
# composes routines from them.
odori_library(odori_learn
  SOURCES sarsa.cc softmax.cc routine_learning.cc routine_variety.cc
  PUBLIC_DEPS odori_common)
