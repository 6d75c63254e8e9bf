// Stands for the renderer's header in the layering check's fixture.
#pragma once
