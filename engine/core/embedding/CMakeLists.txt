# SPDX-License-Identifier: GPL-3.0-or-later
# 2-D maps of embeddings for the GUI's embedding view: PCA and Barnes-Hut t-SNE (Eigen only).
hp_add_core_module(embedding
    SOURCES pca.cpp quadtree.cpp tsne.cpp parallel.cpp
    PUBLIC_LIBS hp_core_base
    PRIVATE_LIBS Eigen3::Eigen Threads::Threads)
